#pragma once
// Postures of the generator's figure as joint-angle vectors of cmu_skeleton(), written in
// words a person would use (how far the upper arm is raised and swung forward, how much
// the elbow bends, how far the torso leans) and turned into the BVH channel values here.
// Every primitive of the generator moves from one of these postures to another.

#include <Eigen/Core>
#include <random>
#include <string_view>

namespace mv {

enum class Side { kLeft, kRight };

/// One arm. Directions are in the chest (Spine1) frame of the figure: the upper arm points
/// along d = (sin(azimuth) cos(height), sin(height), cos(azimuth) cos(height)) with x toward
/// the arm's own side, y up, z forward. Degrees.
struct ArmAngles {
  /// Angle of the upper arm from straight ahead toward the arm's own side; 90 = sideways.
  /// Kept inside (0, 180) so the Euler angles stay away from gimbal lock.
  double azimuth = 80;
  /// Angle of the upper arm above the horizontal; -90 = hanging straight down.
  double height = -75;
  /// Rotation of the upper arm about its own axis; turns the plane the elbow bends in.
  double twist = 0;
  /// Elbow flexion; 0 = straight arm.
  double elbow_flex = 15;
  /// Wrist flexion (palm toward the forearm's front).
  double wrist_flex = 0;
  /// Collarbone raised (shrug) and pulled forward.
  double clavicle_raise = 0;
  double clavicle_forward = 0;
};

/// Torso and head. Degrees; positive lean bends forward, positive twist turns the chest to
/// the figure's left, positive bend tilts it to the left.
struct TorsoAngles {
  double lean = 2;
  double twist = 0;
  double bend = 0;
  double head_pitch = 0;
  double head_turn = 0;
};

/// Writes an arm's channels (LeftShoulder/LeftArm/LeftForeArm/LeftHand or the right ones)
/// into `posture` (kCmuChannelCount values). The right arm is the mirror image of the left
/// through the figure's sagittal plane: the same ArmAngles give a symmetric posture.
void set_arm(Eigen::VectorXd& posture, Side side, const ArmAngles& arm);

/// Writes the torso (LowerBack, Spine, Spine1: lean, twist and bend shared 40/30/30) and
/// the head (Neck1 and Head share pitch and turn) channels into `posture`.
void set_torso(Eigen::VectorXd& posture, const TorsoAngles& torso);

/// The places the generator's primitives start and end.
enum class PostureKind {
  /// Standing relaxed, arms hanging by the sides.
  kIdle,
  /// Both arms reaching forward to a target (height and width vary per reach).
  kReach,
  /// Fighting guard: fists up in front of the chin, elbows in.
  kGuard,
  /// Right arm punched out straight ahead at shoulder height, chest turned into the punch.
  kPunchOut,
  /// Right arm raised at the right side, forearm up, hand beside the head (wave start).
  kWaveRight,
  /// Right hand swept across the body to the left of the face (wave end).
  kWaveLeft,
  /// Right hand in front of the chest, elbow bent: where a hand circle starts and ends.
  kCircleFront,
};

std::string_view to_string(PostureKind kind);

/// A posture of `kind` with its variation: every angle of the posture family is drawn
/// uniformly within base ± amplitude_variation × half-range (the ranges are listed in
/// postures.cpp next to the base angles). amplitude_variation = 0 gives the base posture.
/// Only the upper-body rotation channels are set; the root and the legs are 0.
Eigen::VectorXd sample_posture(PostureKind kind, double amplitude_variation, std::mt19937_64& rng);

}  // namespace mv
