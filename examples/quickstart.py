"""A bixel image with one sharp boundary, evaluated across it next to plain bilinear
interpolation of the same samples: bixels keep the step sharp, bilinear smears it."""

import numpy as np

import bixels

# 6 x 4 samples: dark on the left, bright on the right, with a gentle ramp on each side.
samples = np.array([[0.10, 0.12, 0.14, 0.86, 0.88, 0.90]] * 4, np.float32)
codes = np.full((4, 6), 0xC0, np.uint8)
# Cut every sample edge between columns 2 and 3 (the H bit of column 2), with each tile's
# boundary point at x = (2 + 0.5) / 8 = 0.3125 of the way across: a vertical boundary at
# x = 2.3125.
codes[:, 2] = bixels.encode_codes(True, False, 2, 3)
img = bixels.BixelImage(samples, codes)

xs = np.linspace(1.5, 3.5, 9)
points = np.column_stack([xs, np.full_like(xs, 1.5)])
print(img)
print("    x     bixels  bilinear")
for x, b, p in zip(xs, img.evaluate(points)[:, 0], img.evaluate_bilinear(points)[:, 0]):
    print(f"{x:6.3f}  {b:8.4f}  {p:8.4f}")
