# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""The rectification in OpenCV's terms (a rectifier's --opencv FILE, a
cv::FileStorage YAML) gives OpenCV's own functions our rectified image:
cv2.warpPerspective with its H0 on the books pair (pinhole), and
cv2.initUndistortRectifyMap with its K, D, P = H K then cv2.remap on
gt-distorted (a division lens, fitted by OpenCV's k1 k2 k3), against
warp_epipolar on the rectification file, both bilinear without
anti-aliasing, away from the borders (2 px).  OpenCV's bilinear
interpolation rounds the sample positions to 1/32 px (INTER_TAB_SIZE): a
few pixels on strong edges differ by 2 grey levels, none by more than 4."""
import os
import shutil

from testlib import DEMO_DATA, Skip, run, shared, tmpdir

try:
    import cv2
    import numpy as np
except ImportError:  # pragma: no cover - depends on the machine
    cv2 = None


def compare(d, im0, im1, method, lens, side):
    """(fraction within 1 grey level, largest, mean) of |ours - OpenCV's|."""
    if cv2 is None:
        raise Skip("needs python3-opencv (scripts/install_deps.sh --test)")
    f = lambda n: os.path.join(d, n)  # noqa: E731
    run("sift_match", im0, im1, f("m.txt"), check=0)
    lensopt = ("--distortion", "auto", "--lens", f("L.txt")) if lens else ()
    run("orsa_fundamental", *lensopt, im0, im1, f("m.txt"), f("F.txt"), f("i.txt"), check=0)
    run("rectify_" + method, *lensopt[2:], "--rect", f("r.txt"), "--opencv", f("r.yml"), im0,
        im1, f("F.txt"), f("i.txt"), f("H0.txt"), f("H1.txt"), check=0)
    src = (im0, im1)[side]
    run("warp_epipolar", "--side", side, "--interp", "bilinear", "--no-antialias", src,
        f("r.txt"), f("ours.png"), check=0)
    fs = cv2.FileStorage(f("r.yml"), cv2.FILE_STORAGE_READ)
    W, H = (int(fs.getNode("canvas").at(i).real()) for i in (0, 1))
    im = cv2.imread(src, cv2.IMREAD_UNCHANGED)
    h, w = im.shape[:2]
    Hm = fs.getNode("H%d" % side).mat()
    if lens:
        assert fs.getNode("D%d_error_px" % side).real() < 0.1
        mx, my = cv2.initUndistortRectifyMap(fs.getNode("K%d" % side).mat(),
                                             fs.getNode("D%d" % side).mat(), None,
                                             fs.getNode("P%d" % side).mat(), (W, H),
                                             cv2.CV_32FC1)
        theirs = cv2.remap(im, mx, my, cv2.INTER_LINEAR)
    else:
        assert fs.getNode("D%d_error_px" % side).real() == 0
        theirs = cv2.warpPerspective(im, Hm, (W, H), flags=cv2.INTER_LINEAR)
        ys, xs = np.mgrid[0:H, 0:W]
        p = np.linalg.inv(Hm) @ np.stack([xs.ravel(), ys.ravel(), np.ones(W * H)])
        mx, my = (p[0] / p[2]).reshape(H, W), (p[1] / p[2]).reshape(H, W)
    ours = cv2.imread(f("ours.png"), cv2.IMREAD_UNCHANGED)
    assert ours.shape == theirs.shape, (ours.shape, theirs.shape)
    inside = (mx >= 2) & (mx <= w - 3) & (my >= 2) & (my <= h - 3)
    assert inside.mean() > 0.9, inside.mean()
    diff = np.abs(ours.astype(float) - theirs.astype(float))
    diff = (diff.max(axis=2) if diff.ndim == 3 else diff)[inside]
    return (diff <= 1).mean(), diff.max(), diff.mean()


def test_warp_perspective_with_the_yaml_pinhole():
    d = tmpdir()
    within, worst, mean = compare(d, *(os.path.join(DEMO_DATA, "books", n)
                                       for n in ("left.png", "right.png")), "loop_zhang",
                                  False, 0)
    assert within >= 0.998 and worst <= 2 and mean < 0.3, (within, worst, mean)
    shutil.rmtree(d)


def test_undistort_rectify_map_with_the_yaml_lens():
    g = shared("gt-distorted", "moto_distorted")
    d = tmpdir()
    within, worst, mean = compare(d, os.path.join(g, "im0.png"), os.path.join(g, "im1.png"),
                                  "hartley", True, 1)
    assert within >= 0.98 and worst <= 4 and mean < 0.5, (within, worst, mean)
    shutil.rmtree(d)
