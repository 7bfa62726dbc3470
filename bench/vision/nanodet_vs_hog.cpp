// NanoDet and hog_people side by side on Debian's opencv-doc images (messi5.jpg,
// basketball1.png, vtest.avi frames): persons found, their scores, CPU ms per image, and
// messi5, basketball1 and vtest frame 200 with both detectors' boxes drawn (HOG left,
// NanoDet right) into small PNGs.
//
// NanoDet: the whole image stretched to 416 x 416 (one call). HOG: native resolution
// (input height = image height), as tests/vision/hog_people_test.cpp runs it.
//
//   build/bin/mcdt_nanodet_vs_hog [--out DIR]     (DIR: where the PNGs go, default docs/images)
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include <mcdt/detector.hpp>
#include <mcdt/vision/render.hpp>

#include "cpu_time.hpp"
#include "nanodet_detector.hpp"
#include "rendered_shots.hpp"

namespace {

using mcdt::benchvision::cpu_now;

using namespace mcdt;

struct Panel {
  cv::Mat image;
  std::vector<Box> boxes;
  double ms = 0;
};

Panel run(Detector& d, const cv::Mat& img) {
  Panel p;
  p.image = img.clone();
  const double t0 = cpu_now();
  auto res = run_detector(d, img, "bgr8", {});
  p.ms = 1e3 * (cpu_now() - t0);
  if (res) p.boxes = res->detections.boxes;
  const cv::Scalar colour(0, 255, 0);
  for (const Box& b : p.boxes) {
    cv::rectangle(p.image, cv::Point(int(b.left), int(b.top)), cv::Point(int(b.right), int(b.bottom)), colour,
                  std::max(2, img.cols / 300));
    cv::putText(p.image, cv::format("%.2f", b.score), cv::Point(int(b.left), std::max(12, int(b.top) - 4)),
                cv::FONT_HERSHEY_SIMPLEX, std::max(0.4, img.cols / 1200.0), colour, 1 + img.cols / 600);
  }
  return p;
}

std::string scores(const std::vector<Box>& boxes) {
  std::string s;
  for (const Box& b : boxes) s += (s.empty() ? "" : " ") + cv::format("%.2f", b.score);
  return s.empty() ? "-" : s;
}

}  // namespace

int main(int argc, char** argv) {
  std::string out = "docs/images";
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--out") && i + 1 < argc) out = argv[++i];
    else {
      std::fprintf(stderr, "usage: %s [--out DIR]\n", argv[0]);
      return 2;
    }
  }
  cv::setNumThreads(1);
  benchvision::NanoDet nanodet;
  if (!nanodet.ok()) {
    std::printf("SKIP: %s\n", nanodet.why().c_str());
    return 0;
  }
  const std::string data = "/usr/share/doc/opencv-doc/examples/data/";
  std::vector<std::pair<std::string, cv::Mat>> images = {{"messi5", cv::imread(data + "messi5.jpg")},
                                                          {"basketball1", cv::imread(data + "basketball1.png")}};
  cv::VideoCapture cap(vision::find_vtest_avi());
  cv::Mat f;
  for (int i = 0; i <= 400 && cap.isOpened() && cap.read(f); ++i)
    if (i == 0 || i == 200 || i == 400) images.push_back({"vtest_" + std::to_string(i), f.clone()});

  std::printf("| image | size | HOG persons (scores) | HOG CPU ms | NanoDet persons (scores) | NanoDet CPU ms |\n"
              "|---|---|---|---|---|---|\n");
  for (const auto& [name, img] : images) {
    if (img.empty()) {
      std::printf("| %s | missing (apt install opencv-doc) | | | | |\n", name.c_str());
      continue;
    }
    benchvision::Hog hog(img.rows);
    Panel h = run(hog, img), n = run(nanodet, img);
    std::printf("| %s | %dx%d | %zu (%s) | %.0f | %zu (%s) | %.0f |\n", name.c_str(), img.cols, img.rows,
                h.boxes.size(), scores(h.boxes).c_str(), h.ms, n.boxes.size(), scores(n.boxes).c_str(), n.ms);
    if (name == "vtest_0" || name == "vtest_400") continue;  // the table only: docs shows one vtest frame
    cv::putText(h.image, "HOG", {8, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.9, {0, 0, 255}, 2);
    cv::putText(n.image, "NanoDet", {8, 28}, cv::FONT_HERSHEY_SIMPLEX, 0.9, {0, 0, 255}, 2);
    cv::Mat pair, small;
    cv::hconcat(h.image, n.image, pair);
    const double s = 560.0 / pair.cols;
    cv::resize(pair, small, cv::Size(), s, s, cv::INTER_AREA);
    cv::imwrite(out + "/nanodet_vs_hog_" + name + ".png", small, {cv::IMWRITE_PNG_COMPRESSION, 9});
  }
  return 0;
}
