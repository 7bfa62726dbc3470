#pragma once
/// \file
/// Box utilities shared by detectors and ROI policies: intersection over union and greedy
/// non-maximum suppression.

#include <vector>

#include "mcdt/messages/detections.hpp"

namespace mcdt::vision {

/// Intersection over union of two boxes (0 when either is empty).
double iou(const Box& a, const Box& b);

/// Greedy NMS: boxes sorted by score (descending; ties keep input order), a box is
/// dropped when its IoU with an already kept box exceeds `iou_threshold`. With
/// `per_class`, only boxes of the same class_id suppress each other. Also drops boxes with
/// non-positive width or height, or a non-finite edge.
std::vector<Box> nms(std::vector<Box> boxes, double iou_threshold, bool per_class = true);

}  // namespace mcdt::vision
