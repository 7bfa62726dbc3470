#pragma once
/// \file
/// A small renderer of one camera image of the simulated world: a textured ground plane
/// z = 0, sky above the horizon, and a person pasted as an upright billboard whose head
/// and feet land on the projections of the person's head and feet.
///
/// Geometry is the SDK's camera model (geometry/frames.hpp, pinhole.hpp): world ENU,
/// pose + CameraMount -> optical frame, OpenCV intrinsics (with distortion: each pixel is
/// un-distorted, slower). Pixel (i, j) of the image is the pixel whose centre projects at
/// (u, v) = (i, j), as project_world_point.
///
/// Ground: per pixel, the ray is cut with z = 0 and a procedural periodic texture is
/// sampled (grass-like multi-octave value noise with a grid of sandy paths, deterministic
/// from `seed`), from a mip level chosen by the pixel's ground footprint (no aliasing at
/// grazing angles), blended into haze with distance. Rows run in parallel
/// (cv::parallel_for_): 7680x4320 takes ~1 s on 2 cores.
///
/// Person: a pedestrian crop from OpenCV's sample video vtest.avi (Debian `opencv-doc`),
/// cut at hand-chosen coordinates, with an alpha mask from background subtraction against
/// the median of 20 frames (largest blob, feathered). Its mask's top and bottom map
/// exactly (sub-pixel, one affine warp) to the projected head and feet; width scaled
/// with the same factor (aspect kept), centred on the mean column of head and feet. No
/// video: a drawn silhouette (HOG does not reliably find it; tests using HOG skip).
///
/// \code
///   mcdt::vision::SceneRenderer::Options o;  o.ground.seed = 7;
///   auto r = mcdt::vision::SceneRenderer::create(o);          // loads the sprite once
///   mcdt::vision::RenderPerson person{{10, 0, 0}, 1.7};       // feet at (10, 0, 0)
///   auto img = r->render(K, pose, mount, &person);            // img->image: BGR8, K's size
/// \endcode

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "mcdt/geometry/camera_intrinsics.hpp"
#include "mcdt/geometry/frames.hpp"
#include "mcdt/status.hpp"

namespace mcdt::vision {

/// Which person picture is pasted.
enum class PersonSprite {
  kAuto,        ///< vtest.avi walker 0 if the video is there, else the silhouette
  kVtest0,      ///< vtest.avi frame 200, walker in jeans (HOG margin ~4)
  kVtest1,      ///< vtest.avi frame 0, walker in a dark coat (HOG margin ~2)
  kSilhouette,  ///< a drawn dark silhouette (no data needed)
};
/// "auto", "vtest0", "vtest1", "silhouette".
const char* to_string(PersonSprite s);
Result<PersonSprite> parse_person_sprite(const std::string& name);

/// Where vtest.avi is: $MCDT_VTEST_AVI if set and readable, else Debian's
/// /usr/share/doc/opencv-doc/examples/data/vtest.avi; "" when neither exists (a .gz only
/// is not opened here: the tests' CMake decompresses it and passes the path).
std::string find_vtest_avi();

/// A person picture with its alpha and where head and feet are in it.
struct Sprite {
  cv::Mat bgr;            ///< CV_8UC3
  cv::Mat alpha;          ///< CV_32F in [0, 1], same size
  double head_row = 0;    ///< top edge of the mask, sprite edge coordinates (row r covers [r, r+1))
  double feet_row = 0;    ///< bottom edge of the mask
  double centre_col = 0;  ///< the body's centre column (edge coordinates)
  std::string source;     ///< "vtest.avi frame 200 (596,250 72x130)" or "silhouette"
};

/// Cuts sprite kVtest0 / kVtest1 out of `vtest_path`. NotFound when the file cannot be read.
Result<Sprite> load_vtest_sprite(PersonSprite which, const std::string& vtest_path);
/// The drawn fallback.
Sprite silhouette_sprite();

/// The ground texture: one periodic tile repeated over the plane.
struct GroundTextureOptions {
  std::uint64_t seed = 1;
  double tile_metres = 16.0;  ///< side of the repeated tile, m
  int tile_px = 2048;         ///< its resolution (power of two), px: 7.8 mm per texel
  double path_spacing = 8.0;  ///< distance between paths, m (must divide tile_metres)
  double path_width = 1.2;    ///< m
};

struct RenderPerson {
  Eigen::Vector3d feet = Eigen::Vector3d::Zero();  ///< ground point under the person, world
  double height = 1.7;                              ///< m; head at feet + (0, 0, height)
};

struct RenderResult {
  cv::Mat image;              ///< BGR8, intrinsics' size
  bool person_drawn = false;  ///< head and feet in front of the camera and the box overlapping the image
  double head_v = 0, feet_v = 0, centre_u = 0;  ///< projected head / feet rows, centre column (pixel coords)
  double render_ms = 0;       ///< wall time of render()
};

class SceneRenderer {
 public:
  struct Options {
    GroundTextureOptions ground;
    PersonSprite sprite = PersonSprite::kAuto;
    std::string vtest_path;        ///< "" = find_vtest_avi()
    double haze_distance = 600.0;  ///< m: ground colour fades to haze as 1 - exp(-range / this)
  };

  /// Builds the texture pyramid and loads the sprite. An explicitly requested vtest sprite
  /// without the video is NotFound; kAuto falls back to the silhouette.
  static Result<SceneRenderer> create(const Options& options);

  /// One image. InvalidArgument on invalid intrinsics / mount or non-finite pose.
  /// `person` may be null (ground and sky only).
  Result<RenderResult> render(const geometry::CameraIntrinsics& K, const geometry::Pose& pose,
                              const geometry::CameraMount& mount, const RenderPerson* person) const;

  const Sprite& sprite() const { return *sprite_; }
  /// True when the sprite is a vtest.avi crop (HOG finds it), false for the silhouette.
  bool sprite_from_video() const { return from_video_; }
  const Options& options() const { return options_; }

 private:
  Options options_;
  std::shared_ptr<const std::vector<cv::Mat>> mips_;  ///< level 0 = tile_px, halving
  std::shared_ptr<const Sprite> sprite_;
  bool from_video_ = false;
};

/// The procedural tile alone (level 0), for inspection.
cv::Mat make_ground_texture(const GroundTextureOptions& options);

/// The image row where the horizon (world rays with z = 0) crosses column u, or nullopt
/// when the horizon line is (nearly) vertical at u. Pinhole (distortion ignored).
std::optional<double> horizon_row(const geometry::CameraIntrinsics& K, const geometry::Pose& pose,
                                  const geometry::CameraMount& mount, double u);

}  // namespace mcdt::vision
