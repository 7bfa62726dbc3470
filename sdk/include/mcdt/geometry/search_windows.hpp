#pragma once
/// \file
/// Where to look for a person nobody tracks: the camera's ground footprint, cut into
/// detector windows sized for a person of the prior height.
///
/// A whole high-resolution frame shrunk to the detector's input makes a person at 15-20 m
/// about 10 % of the input's height, where an SSD-class detector finds almost nothing
/// (paper Sec. III-D: the chance falls below 30 % relative height and vanishes at 10 %).
/// A search window instead is sized so that a person of the prior height standing at the
/// window's range fills `fill` (default 0.375, the middle of 35-40 %) of its height.
///
/// Windows are laid out in horizontal bands, nearest ground first (the image bottom for
/// a camera pitched down), each band from the image centre outward. A band's "range" is the ground point seen at the middle of the
/// rows where a person's feet can be with the whole person inside the window; the window
/// height H solves H = person_px(range(H)) / fill. Consecutive bands overlap by 1.15 person
/// heights, windows in a band by 0.58 (shoulders plus box noise; 15 % for the person's
/// size changing across a band), so a
/// person standing anywhere on the visible ground inside `max_range` is wholly inside at
/// least one window. The ground is the plane z = ground_z of the world frame.
///
/// \code
///   SearchWindowOptions o;                      // fill 0.375, aspect 4:3, prior 1.69 m
///   auto windows = search_windows(K, pose, mount, o);
///   if (!windows) return windows.status();      // bad input
///   detector.run(image, (*windows)[k % windows->size()].rect);   // one per frame
/// \endcode

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "mcdt/geometry/box_measurement.hpp"
#include "mcdt/geometry/camera_intrinsics.hpp"
#include "mcdt/geometry/frames.hpp"
#include "mcdt/geometry/image_types.hpp"

namespace mcdt::geometry {

/// Where the pixel's ray meets the plane z = ground_z; nullopt at or above the horizon or
/// when the distortion cannot be inverted.
std::optional<Eigen::Vector3d> ground_point(const CameraIntrinsics& K, const Pose& pose,
                                            const CameraMount& mount, const Eigen::Vector2d& uv,
                                            double ground_z = 0.0);

/// The visible ground: the image border's rays (`samples_per_edge` per edge, clockwise
/// from the top-left corner) met with the ground plane; a ray at or above the horizon, or
/// meeting the ground beyond `max_range` (horizontal distance from the camera), ends at
/// max_range in its horizontal direction. Points in the world frame, z = ground_z.
std::vector<Eigen::Vector3d> ground_footprint(const CameraIntrinsics& K, const Pose& pose,
                                              const CameraMount& mount, double max_range,
                                              double ground_z = 0.0, int samples_per_edge = 16);

struct SearchWindowOptions {
  double fill = 0.375;          ///< person height / window height at the window's range
  double aspect = 4.0 / 3.0;    ///< window width : height (as the active ROI)
  double max_range = 40.0;      ///< farthest ground searched, horizontal m from the camera
  double ground_z = 0.0;        ///< the ground plane, world z, m
  PersonHeightPrior height;     ///< only the mean sizes the windows
};

struct SearchWindow {
  ImageRect rect;               ///< full-image pixels, inside the image
  Eigen::Vector3d ground = Eigen::Vector3d::Zero();  ///< ground point at the window's centre column and range
  double range = 0;             ///< horizontal camera -> `ground` distance, m
  double person_px = 0;         ///< a prior-height person at `ground`, px
  double centre_offset_px = 0;  ///< from the window's centre to the image centre, px
};

/// Where an unseeded search begins: the nearest ground (the image bottom), or the image
/// centre (where the robot points its camera: a formation faces the person).
enum class SearchStart { kNearest, kImageCentre };

/// The windows, nearest band first, each band from the image centre outward. Empty when no ground is in
/// view within max_range. Fails on bad input (intrinsics, pose, options).
Result<std::vector<SearchWindow>> search_windows(const CameraIntrinsics& K, const Pose& pose,
                                                 const CameraMount& mount,
                                                 const SearchWindowOptions& options = {});

/// Indices of `windows` in visiting order: by horizontal distance of their ground point
/// from `seed` (the last estimate of a lost track, a teammate's track), nearest first;
/// without a seed, in the given (nearest band first) order, or by centre_offset_px.
std::vector<std::size_t> search_order(const std::vector<SearchWindow>& windows,
                                      const std::optional<Eigen::Vector3d>& seed,
                                      SearchStart start = SearchStart::kNearest);

}  // namespace mcdt::geometry
