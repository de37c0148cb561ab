// The link kinds in the chain's per-link steps (private to the library): ChainKind<kind>, a
// struct of the same static functions for every kind, one for each step whose work depends on
// the kind, written in its own file (link_kind_rigid.hpp, link_kind_tether.hpp, inline: the hot
// path calls them once per link and evaluation); the steps reach them through
// forKind<ChainKind> (compile/link_kind.hpp, the one switch on LinkModel::kind). What every
// kind shares (the joint's kinematics, eqs. 26 and 34, the joint-force solve) stays in the steps
// themselves (dynamics.cpp).
#pragma once

#include "chain/workspace.hpp"
#include "compile/link_kind.hpp"

namespace tethys::detail {

template <LinkKind>
struct ChainKind;

/// A rigid body (docs/theory.md 2.1): attitude by a quaternion, angular velocity in body axes.
template <>
struct ChainKind<LinkKind::kRigid> {
  /// The caches its evaluations fill beyond the common ones, sized once (none).
  static void allocate(const LinkModel& lm, LinkCache& c);
  /// After the origin D: the attitude, the mass properties (a deployer's with its stowed
  /// tether) and the next link's attachment point.
  static void positions(const Model& model, WorkspaceData& ws, int k, const double* y);
  /// From the link's rates in the state (after Ddot): the angular velocity.
  static void velocities(const LinkModel& lm, const double* rates, LinkCache& c);
  /// Its terms M, h, B (T 2) and the environment's forces on it.
  static void terms(const Model& model, WorkspaceData& ws, int k);
  /// The bias of its frame's angular acceleration that the next joint carries (none: omega is
  /// a state).
  static Vec3 omegadotBias(const LinkCache&) { return Vec3::Zero(); }
  /// The derivative of its coordinates: the quaternion's from omega.
  static void coordinateRates(const LinkLayout& L, const LinkCache& c, const double* y,
                              double* ydot);
  /// What a LinkView shows of it beyond the common fields (nothing).
  static void view(const LinkCache&, LinkView&) {}
};

/// A tether (docs/theory.md 2.2): pitch and roll of its frame, its length (prescribed or a reel's
/// state) and its modal coordinates.
template <>
struct ChainKind<LinkKind::kTether> {
  static void allocate(const LinkModel& lm, LinkCache& c);
  /// After the origin D: the length (its deployer's sample, or its own) and the position fields
  /// over the modal basis.
  static void positions(const Model& model, WorkspaceData& ws, int k, const double* y);
  /// The velocity fields from the angle and modal rates.
  static void velocities(const LinkModel& lm, const double* rates, LinkCache& c);
  /// Its terms (T 5-T 8), a tension reel's h per unit lddot, the current of a profile (when no
  /// control pass sets it) and the environment's forces along it.
  static void terms(const Model& model, WorkspaceData& ws, int k);
  /// Edot thetadot: the angles' rates turn the frame's axes.
  static Vec3 omegadotBias(const LinkCache& c) { return c.tether.omegadot_bias_B; }
  /// The derivative of its coordinates: their rates.
  static void coordinateRates(const LinkLayout& L, const LinkCache& c, const double* y,
                              double* ydot);
  /// Length, rates, reel commands and modal coordinates.
  static void view(const LinkCache& c, LinkView& v);
};

/// A tether of beads (docs/theory.md 15): the beads' positions and velocities relative to the
/// exit at its origin D; its frame is P (T = I, omega = 0), its tip the last bead.
template <>
struct ChainKind<LinkKind::kBeads> {
  /// Its caches and its constant B = [0, ..., 0, I] (the tip is the last bead).
  static void allocate(const LinkModel& lm, LinkCache& c);
  /// After the origin D: the beads' offsets, the mass properties and the tip.
  static void positions(const Model& model, WorkspaceData& ws, int k, const double* y);
  /// The beads' velocities (v holds them absolute: Ddot + w_j).
  static void velocities(const LinkModel& lm, const double* rates, LinkCache& c);
  /// M (diagonal, T 92), the segments' tensions and h (T 94).
  static void terms(const Model& model, WorkspaceData& ws, int k);
  static Vec3 omegadotBias(const LinkCache&) { return Vec3::Zero(); }
  /// The offsets' rates w_j and the relative velocities' udot_j - Dddot (T 96).
  static void coordinateRates(const LinkLayout& L, const LinkCache& c, const double* y,
                              double* ydot);
  /// Its length.
  static void view(const LinkCache& c, LinkView& v);
};

using RigidKind = ChainKind<LinkKind::kRigid>;
using TetherKind = ChainKind<LinkKind::kTether>;
using BeadsKind = ChainKind<LinkKind::kBeads>;

}  // namespace tethys::detail

// The kinds' functions (after the declarations, which they include too).
#include "chain/link_kind_beads.hpp"
#include "chain/link_kind_rigid.hpp"
#include "chain/link_kind_tether.hpp"
