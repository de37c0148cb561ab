// The one dispatch on a link's kind (private to the library). A layer whose work depends on the
// kind writes its part as a class template over the kind, specialized for every kind (the
// state's layout: LayoutKind in compile/compile.cpp; the chain's steps: ChainKind in
// chain/link_kinds.hpp; the invariants': InvariantKind in outputs/invariants.cpp), and reaches
// it through forKind<Part>. A new kind is one case here
// and a specialization of every part (a missing one does not compile; -Wswitch names a missing
// case).
#pragma once

#include "tethys/spec.hpp"

namespace tethys::detail {

/// step(Part<kind>{}) for the link's kind: the library's one switch on LinkModel::kind.
template <template <LinkKind> class Part, class Step>
inline decltype(auto) forKind(LinkKind kind, Step&& step) {
  switch (kind) {
    case LinkKind::kRigid:
      return step(Part<LinkKind::kRigid>{});
    case LinkKind::kTether:
      return step(Part<LinkKind::kTether>{});
    case LinkKind::kBeads:
      return step(Part<LinkKind::kBeads>{});
  }
  __builtin_unreachable();
}

}  // namespace tethys::detail
