#pragma once
// Task-space references for the closed-loop IK methods of thesis chapter 3: a pure function of time with
// position, velocity and acceleration in task coordinates (KDL trajectory Pos/Vel/Acc, style.md §3).
#include <memory>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

#include "armlab/kinematics/models.hpp"
#include "armlab/util/types.hpp"

namespace armlab {

/// The task coordinates a closed-loop method controls: a selection of (x, y, z, yaw). yaw is φz of (3.19); its
/// rate is the ωz row of the geometric Jacobian, exact while roll and pitch stay constant (planar arm, SCARA).
enum class TaskAxis { x, y, z, yaw };
const char* toString(TaskAxis axis);

class CartesianTrajectory {
 public:
  virtual ~CartesianTrajectory() = default;
  virtual std::vector<TaskAxis> axes() const = 0;
  int dimension() const { return static_cast<int>(axes().size()); }
  virtual std::string description() const = 0;
  /// x_d, ẋ_d, ẍ_d at time t (each sized dimension()).
  virtual void evaluate(double t, VectorRef position, VectorRef velocity, VectorRef acceleration) const = 0;
  /// The joint configuration that realises the reference at t, when the trajectory was built from one
  /// (used as the start "on the trajectory"); empty otherwise.
  virtual std::optional<Vector> referenceJoints(double t) const {
    (void)t;
    return std::nullopt;
  }
  virtual std::unique_ptr<CartesianTrajectory> clone() const = 0;
};

/// A constant point (e.g. the 2-link target (−0.5, 0.8) of §3.2.1). Throws InputError on a size mismatch or a
/// non-finite value.
std::unique_ptr<CartesianTrajectory> makeCartesianSetpoint(const std::vector<TaskAxis>& axes, const Vector& point);

/// A straight line out and back: x_d = from + (to − from)(1 − cos(2πt/T))/2 for t ∈ [0, T] (at `to` at T/2, at
/// rest at 0 and T), x_d = from outside [0, T]; for passes near and beyond a singular boundary (issue 15). Throws InputError on size mismatch, non-finite
/// values or T ≤ 0.
std::unique_ptr<CartesianTrajectory> makeCartesianLine(const std::vector<TaskAxis>& axes, const Vector& from,
                                                       const Vector& to, double period);

/// SCARA reference of (3.49)–(3.51) (nonsingular) or (3.56)–(3.58) (singular pass, thesis E12):
///   θ1_d = π/3 + 0.1 sin 7t,  θ1_d + θ2_d = π/2 + 0.1 sin 7t + c cos t,  θ4_d = 0 (thesis C6),
///   x_d = L11 cos θ1_d + L2 cos(θ1_d + θ2_d), y_d likewise with sin, z_d = 1 + v t, yaw_d = θ1_d + θ2_d − θ4_d,
/// with c = 0.1, v = 0.1 for (3.49)–(3.51) and c = −π/6, v = 1.1 for (3.56)–(3.58). With L11 = L2 = 1 these are the
/// printed formulas; for (3.56) θ2_d = (π/6)(1 − cos t) vanishes at t = 2kπ (E12). Axes (x, y, z, yaw).
std::unique_ptr<CartesianTrajectory> makeScaraTrajectory349(const ScaraParameters& parameters = {});
std::unique_ptr<CartesianTrajectory> makeScaraTrajectory356(const ScaraParameters& parameters = {});

/// The constants of those references, in general form:
///   θ1_d = a0 + A sin ωt,  θ1_d + θ2_d = b0 + A sin ωt + c cos t,  z_d = z0 + v t.
/// (3.49): a0 = π/3, b0 = π/2, A = 0.1, ω = 7, c = 0.1, z0 = 1, v = 0.1; (3.56): the same with c = −π/6, v = 1.1.
struct ScaraTrajectoryConstants {
  double link1Offset = std::numbers::pi / 3;     ///< a0 (rad)
  double absoluteOffset = std::numbers::pi / 2;  ///< b0 (rad)
  double amplitude = 0.1;                        ///< A (rad)
  double frequency = 7.0;                        ///< ω (rad/s)
  double cosineAmplitude = 0.1;                  ///< c (rad)
  double zStart = 1.0;                           ///< z0 (m)
  double zRate = 0.1;                            ///< v (m/s)
};
/// The constants of (3.49)–(3.51) and of (3.56)–(3.58).
ScaraTrajectoryConstants scaraConstants349();
ScaraTrajectoryConstants scaraConstants356();
/// The SCARA reference with any constants (`label` names it in the description). Throws InputError on a
/// non-finite constant.
std::unique_ptr<CartesianTrajectory> makeScaraTrajectory(const ScaraTrajectoryConstants& constants,
                                                         const std::string& label,
                                                         const ScaraParameters& parameters = {});

}  // namespace armlab
