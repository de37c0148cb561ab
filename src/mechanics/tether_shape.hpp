// Compile-time sizes of a tether's per-link kernels (private to the library). The kernels of
// link_tether.cpp and tether_strain.cpp are templates on the numbers of modes, instantiated
// twice: with the sizes known at run time (any tether), and with one mode per direction (the
// common case) where every loop has a constant trip count and every field a fixed size. At
// these sizes (a 3 x 8 field, an 8 x 8 mass matrix) the loops' and the dynamic sizes' overhead,
// not the arithmetic, was most of the per-link cost (docs/performance.md 4).
#pragma once

#include "mechanics/links.hpp"

namespace tethys::detail {

/// NX longitudinal modes and NT in each transverse direction; NX = -1: sizes at run time.
template <int NX, int NT>
struct TetherShape {
  static constexpr bool kFixed = NX >= 0;
  static constexpr ModalLayout kLayout = kFixed ? ModalLayout(NX, NT, NT) : ModalLayout();
  static constexpr int NB = kFixed ? kLayout.nb : Eigen::Dynamic;    // basis functions
  static constexpr int NF = kFixed ? kLayout.nf() : Eigen::Dynamic;  // modal coordinates
  static constexpr int NV = kFixed ? kTetherModalVelocity + NF : Eigen::Dynamic;  // link velocity
  static constexpr int NTR = kFixed ? NT : Eigen::Dynamic;  // transverse shapes

  /// The layout the kernel works with: the constant one, or the tether's own.
  static ModalLayout layout(const ModalLayout& runtime) { return kFixed ? kLayout : runtime; }

  // Views of the caches' (dynamic) storage with these sizes.
  using Field = Eigen::Map<Eigen::Matrix<double, 3, NB>>;  // coefficients over the basis
  using ConstField = Eigen::Map<const Eigen::Matrix<double, 3, NB>>;
  using GramField = Eigen::Map<Eigen::Matrix<double, NB, 3>>;    // G C^T
  using Gram = Eigen::Map<const Eigen::Matrix<double, NB, NB>>;  // G
  using Basis = Eigen::Map<const Eigen::Matrix<double, NB, 1>>;  // int B dxi
  using ConstModal = Eigen::Map<const Eigen::Matrix<double, NF, 1>>;
  using Transverse = Eigen::Map<Eigen::Matrix<double, NTR, 1>>;  // over the transverse shapes
  using TransverseSquare = Eigen::Map<Eigen::Matrix<double, NTR, NTR>>;
  using LinkMatrix = Eigen::Map<Eigen::Matrix<double, NV, NV>>;  // nv x nv
  using LinkVector = Eigen::Map<Eigen::Matrix<double, NV, 1>>;
  using JointJacobian = Eigen::Map<Eigen::Matrix<double, 3, NV>>;

  /// Scratch over the transverse shapes (nt, nt x nt): a local with fixed sizes (in registers,
  /// unaliased), a view of the cache's storage otherwise.
  static auto transverseScratch(VecX& storage) {
    if constexpr (kFixed)
      return Eigen::Matrix<double, NT, 1>();
    else
      return Transverse(storage.data(), storage.size());
  }
  static auto transverseSquareScratch(MatX& storage) {
    if constexpr (kFixed)
      return Eigen::Matrix<double, NT, NT>();
    else
      return TransverseSquare(storage.data(), storage.rows(), storage.cols());
  }
};

/// Calls f.template operator()<NX, NT>() with the fixed sizes of one mode per direction when the
/// layout has them, with the run-time sizes otherwise.
template <class F>
decltype(auto) dispatchTetherShape(const ModalLayout& layout, F&& f) {
  if (layout.nx == 1 && layout.ny == 1 && layout.nz == 1) return f.template operator()<1, 1>();
  return f.template operator()<-1, -1>();
}

}  // namespace tethys::detail
