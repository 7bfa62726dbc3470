#include "mcdt/vision/boxes.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace mcdt::vision {

double iou(const Box& a, const Box& b) {
  const double iw = std::min(a.right, b.right) - std::max(a.left, b.left);
  const double ih = std::min(a.bottom, b.bottom) - std::max(a.top, b.top);
  if (!(iw > 0 && ih > 0)) return 0.0;
  const double inter = iw * ih;
  const double uni = a.width() * a.height() + b.width() * b.height() - inter;
  return uni > 0 ? inter / uni : 0.0;
}

std::vector<Box> nms(std::vector<Box> boxes, double iou_threshold, bool per_class) {
  boxes.erase(std::remove_if(boxes.begin(), boxes.end(),
                             [](const Box& b) {
                               return !(std::isfinite(b.left) && std::isfinite(b.right) && std::isfinite(b.top) &&
                                        std::isfinite(b.bottom) && b.width() > 0 && b.height() > 0);
                             }),
              boxes.end());
  std::vector<std::size_t> order(boxes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](std::size_t i, std::size_t j) { return boxes[i].score > boxes[j].score; });
  std::vector<Box> kept;
  kept.reserve(boxes.size());
  for (std::size_t i : order) {
    const Box& b = boxes[i];
    bool suppressed = false;
    for (const Box& k : kept) {
      if (per_class && k.class_id != b.class_id) continue;
      if (iou(k, b) > iou_threshold) {
        suppressed = true;
        break;
      }
    }
    if (!suppressed) kept.push_back(b);
  }
  return kept;
}

}  // namespace mcdt::vision
