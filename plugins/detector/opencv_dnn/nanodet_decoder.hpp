#pragma once
/// \file
/// Decoder of NanoDet / GFL heads (Li et al., "Generalized Focal Loss", 2020): per feature
/// level (stride s, a W/s x H/s grid, cells row-major) one class-score output [1, N, C]
/// (sigmoid already applied) and one box-distribution output [1, N, 4 (reg_max + 1)].
/// Each box side (left, top, right, bottom, in that order) is a softmax over reg_max + 1
/// bins; its distance from the cell centre is the distribution's mean times s:
///
///   d_k = s * sum_j j softmax(logits_k)_j,   centre = ((col + offset) s, (row + offset) s)
///   box = [cx - d_0, cy - d_1, cx + d_2, cy + d_3]   (input pixels)
///
/// offset is 0.5 for NanoDet 0.x / GFL ("legacy") heads, 0 for NanoDet-Plus.

#include <vector>

#include <opencv2/core.hpp>

#include "dnn_decoders.hpp"

namespace mcdt::vision {

/// One feature level: its stride and its two outputs (views into the net's blobs).
struct NanoDetLevel {
  int stride = 0;
  int grid_width = 0, grid_height = 0;
  cv::Mat scores;         ///< [1, N, C]
  cv::Mat distributions;  ///< [1, N, 4 (reg_max + 1)]
};

/// Pairs the outputs into levels: an output with 4 (reg_max + 1) channels is a level's
/// distributions, one with any other channel count its scores; the pair shares N, and the
/// stride is the s in {4, 8, ..., 128} with ceil(W/s) ceil(H/s) = N. Error (naming the
/// shapes) when an output fits nothing, a level lacks its pair, or two levels share N.
Result<std::vector<NanoDetLevel>> match_nanodet_outputs(const std::vector<cv::Mat>& outputs,
                                                        const DecodeOptions& options);

/// Boxes of every (cell, kept class) whose score reaches the threshold, in input pixels,
/// clipped to the input; no NMS (the caller runs it).
Result<std::vector<Box>> decode_nanodet(const std::vector<cv::Mat>& outputs, const DecodeOptions& options);

}  // namespace mcdt::vision
