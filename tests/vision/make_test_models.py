#!/usr/bin/env python3
"""Writes the tiny ONNX detectors the opencv_dnn tests run (no weights downloaded).

Each model is  input [1,3,H,W] -> GlobalAveragePool -> 1x1 Conv (zero weights, the bias
holds the detections) -> Reshape to the detector's output layout (nanodet_test: Split into
the six outputs of a NanoDet head, each reshaped).  Whatever the image,
the output is the bias: known detections that the decoders must reproduce.

usage: make_test_models.py OUTDIR
"""
import os
import sys

import numpy as np
import onnx
from onnx import TensorProto, helper, numpy_helper


def constant_detector(path, values, out_shape, input_hw=(300, 300)):
    values = np.asarray(values, dtype=np.float32).ravel()
    k = values.size
    assert int(np.prod(out_shape)) == k, (out_shape, k)
    h, w = input_hw
    inits = [
        numpy_helper.from_array(np.zeros((k, 3, 1, 1), np.float32), "W"),
        numpy_helper.from_array(values, "B"),
        numpy_helper.from_array(np.asarray(out_shape, np.int64), "shape"),
    ]
    nodes = [
        helper.make_node("GlobalAveragePool", ["input"], ["gap"]),
        helper.make_node("Conv", ["gap", "W", "B"], ["conv"], kernel_shape=[1, 1]),
        helper.make_node("Reshape", ["conv", "shape"], ["output"]),
    ]
    graph = helper.make_graph(
        nodes, "constant_detector",
        [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, h, w])],
        [helper.make_tensor_value_info("output", TensorProto.FLOAT, list(out_shape))],
        initializer=inits)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)],
                              producer_name="mcdt-tests")
    model.ir_version = 7
    onnx.checker.check_model(model)
    onnx.save(model, path)


def constant_multi_output(path, outputs, input_hw):
    """Like constant_detector, with several outputs: the Conv's bias is split and reshaped."""
    flat = [np.asarray(v, np.float32).ravel() for _, v in outputs]
    sizes = [f.size for f in flat]
    k = sum(sizes)
    h, w = input_hw
    inits = [
        numpy_helper.from_array(np.zeros((k, 3, 1, 1), np.float32), "W"),
        numpy_helper.from_array(np.concatenate(flat), "B"),
    ]
    parts = [f"part{i}" for i in range(len(outputs))]
    nodes = [
        helper.make_node("GlobalAveragePool", ["input"], ["gap"]),
        helper.make_node("Conv", ["gap", "W", "B"], ["conv"], kernel_shape=[1, 1]),
        helper.make_node("Split", ["conv"], parts, axis=1, split=sizes),
    ]
    for part, (name, value) in zip(parts, outputs):
        inits.append(numpy_helper.from_array(np.asarray(value.shape, np.int64), name + "_shape"))
        nodes.append(helper.make_node("Reshape", [part, name + "_shape"], [name]))
    graph = helper.make_graph(
        nodes, "constant_multi_output",
        [helper.make_tensor_value_info("input", TensorProto.FLOAT, [1, 3, h, w])],
        [helper.make_tensor_value_info(n, TensorProto.FLOAT, list(v.shape)) for n, v in outputs],
        initializer=inits)
    model = helper.make_model(graph, opset_imports=[helper.make_opsetid("", 11)], producer_name="mcdt-tests")
    model.ir_version = 7
    onnx.checker.check_model(model)
    onnx.save(model, path)


def nanodet_head(size=64, classes=2, reg_max=10):
    """A NanoDet head's outputs (strides 8, 16, 32) with three known candidates."""
    bins = reg_max + 1
    levels = {}
    for s in (8, 16, 32):
        n = (size // s) ** 2
        levels[s] = (np.zeros((1, n, classes), np.float32), np.zeros((1, n, 4 * bins), np.float32))

    def put(stride, row, col, cls, score, sides_in_bins):
        scores, dist = levels[stride]
        cell = row * (size // stride) + col
        scores[0, cell, cls] = score
        for k, b in enumerate(sides_in_bins):  # all of side k's mass on bin b
            dist[0, cell, k * bins + b] = 40.0

    put(16, 1, 2, 0, 0.8, [1, 1, 1, 1])  # centre (40, 24), 16 px each side: person (24, 8, 56, 40)
    put(8, 2, 4, 0, 0.6, [2, 2, 2, 2])   # centre (36, 20), (20, 4, 52, 36): IoU 0.62 -> NMS
    put(32, 1, 1, 1, 0.9, [0, 0, 1, 1])  # class 1 (not a person)
    out = []
    for s in (8, 16, 32):
        out += [(f"cls_stride{s}", levels[s][0]), (f"reg_stride{s}", levels[s][1])]
    return out


def main():
    out = sys.argv[1]
    os.makedirs(out, exist_ok=True)
    # SSD [1,1,N,7]: image_id, label, score, x1, y1, x2, y2 (normalised to the input).
    ssd = [
        [0, 15, 0.90, 0.25, 0.10, 0.50, 0.90],  # person, kept
        [0, 7, 0.95, 0.60, 0.60, 0.90, 0.90],   # car: filtered by class
        [0, 15, 0.20, 0.00, 0.00, 0.20, 0.20],  # person below the 0.3 threshold
        [0, 15, 0.80, 0.26, 0.11, 0.51, 0.91],  # duplicate of the first: removed by NMS
    ]
    constant_detector(os.path.join(out, "ssd_test.onnx"), ssd, [1, 1, len(ssd), 7])

    # YOLOv5 [1,N,5+C], C = 2, boxes in input pixels (cx, cy, w, h), 320x320 input.
    v5 = [
        [160, 120, 64, 160, 0.90, 0.80, 0.10],  # class 0, score 0.72
        [162, 122, 64, 160, 0.90, 0.60, 0.10],  # duplicate, 0.54: NMS
        [40, 40, 20, 20, 0.10, 0.90, 0.10],     # low objectness
        [250, 250, 40, 40, 0.90, 0.10, 0.90],   # class 1 (not a person)
    ]
    constant_detector(os.path.join(out, "yolov5_test.onnx"), v5, [1, len(v5), 7], (320, 320))

    # YOLOv8 [1,4+C,N], C = 2, N = 8 anchors (anchors last), no objectness.
    anchors = np.zeros((8, 6), np.float32)
    anchors[:, 0:4] = [10, 10, 4, 4]
    anchors[:, 4:6] = 0.01
    anchors[3] = [160, 160, 80, 200, 0.85, 0.05]  # class 0
    anchors[5] = [60, 200, 30, 30, 0.02, 0.70]    # class 1
    constant_detector(os.path.join(out, "yolov8_test.onnx"), anchors.T.copy(), [1, 6, 8], (320, 320))

    # NanoDet [1,N,C] + [1,N,44] per stride 8/16/32 on a 64x64 input.
    constant_multi_output(os.path.join(out, "nanodet_test.onnx"), nanodet_head(), (64, 64))

    # An output that fits no decoder.
    constant_detector(os.path.join(out, "wrong_shape.onnx"), np.zeros(24), [1, 2, 3, 4])
    return 0


if __name__ == "__main__":
    sys.exit(main())
