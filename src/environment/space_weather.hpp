// Reading a space-weather file (docs/theory.md 11.4, T 86a; the lookup is SpaceWeather::at in
// tethys/environment.hpp).
#pragma once

#include <stdexcept>
#include <string>

#include "tethys/environment.hpp"

namespace tethys {

/// A space-weather file that is not one: where (file:line:column) and why.
struct SpaceWeatherError : std::runtime_error {
  SpaceWeatherError(std::string where_, const std::string& what)
      : std::runtime_error(what), where(std::move(where_)) {}
  std::string where;
};

/// The days of a file in CelesTrak's CSV format (the header DATE,BSRN,ND,KP1..KP8,KP_SUM,
/// AP1..AP8,AP_AVG,CP,C9,ISN,F10.7_OBS,F10.7_ADJ,F10.7_DATA_TYPE,F10.7_OBS_CENTER81,...; the
/// columns found by name), one row a day in order. `file` names it in the errors.
SpaceWeather parseSpaceWeather(const std::string& text, const std::string& file);

}  // namespace tethys
