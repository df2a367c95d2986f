#!/usr/bin/env python3
# SPDX-License-Identifier: BSD-2-Clause
"""The demo: chain the executables on a pair, as the IPOL run command does.

    python3 demo/run_demo.py [options] im0 im1 --out DIR
        [--method all|hartley|loop_zhang|gluckman|quasi_euclidean|polar|calibrated]
        [--cameras P0.txt P1.txt | --cameras-if-present P0.txt P1.txt]
        [--ratio R] [--precision P] [--frame full|valid|input]
        [--distortion estimate|none] [--full-size auto|all]
        [--match-max-pixels N] [--bin DIR] [--ipol]

Steps: to_png (JPEG, TIFF, BMP inputs; PNG are copied as they are) ->
sift_match (on copies reduced to --match-max-pixels, the matches taken back
to the full images) -> orsa_fundamental -> each rectifier -> rectify_metrics
-> warp_epipolar (rectified images with epipolar lines and inliers, the same
lines on the original images) -> compose_pair (side-by-side composites;
rectify_polar writes its own, from the images in memory).
'all' runs every uncalibrated method, and the calibrated one too when camera
matrices are given.  A method that fails is reported with its reason and the
others still run.  When the chain cannot run at all (too few matches, no
meaningful F, a bad file), DIR/demo_failure.txt says why in a sentence; the
exit status is then 1, or 0 with --ipol (IPOL's convention: a non-zero
status is a "runtime error" of the demo itself).

Writes into DIR a fresh set of files (those of an earlier run into DIR are
replaced or removed; no other file is touched): input_0.png, input_1.png
and their display copies input_k_preview.png, matches.txt, inliers.txt,
F.txt, inputs_matches.png, one folder per method (H0.txt, H1.txt;
preview_0.png, preview_1.png, original_0.png, original_1.png and
composite.png at display size; rectified_0.png, rectified_1.png at full
size - every method's when the inputs are at most 4 Mpx, else the
recommended one's), algo_info.txt (key=value lines, read by IPOL's results
page), summary.json and index.html.
"""
import argparse
import concurrent.futures
import json
import math
import os
import shutil
import signal
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import epirect  # noqa: E402
from epirect import page, verdict  # noqa: E402

UNCALIBRATED = list(epirect.METHODS) + ["polar"]
ALL_METHODS = UNCALIBRATED + ["calibrated"]
LINES = 12
# SIFT's memory grows by about 0.4 GB per megapixel and image: above this
# budget per image the matches are found on reduced copies (src/README.txt, LARGE
# IMAGES, for what it costs in accuracy).
MATCH_MAX_PIXELS = 3000000
# The method chains run two at a time (two cores) on inputs up to this size;
# above, one at a time (each warp already uses both cores, and memory).
CHAINS_IN_PARALLEL = 2
PARALLEL_MAX_PIXELS = 4000000
# What the page shows is made at display size (ipol_description.json's
# galleries, index.html): each rectified preview and original at most
# PREVIEW_MAX_PIXELS, each composite (two previews) at most
# COMPOSITE_MAX_PIXELS, resampled once at that size (warp_epipolar
# --max-pixels) from display copies of the inputs of at most
# SOURCE_MAX_PIXELS (to_png --max-pixels), not decoded again from the
# full-size files.  Sized so that a 24 Mpx run writes at most 60 MB with its
# full-size pair (src/README.txt, LARGE IMAGES).
PREVIEW_MAX_PIXELS = 500000
COMPOSITE_MAX_PIXELS = 1000000
SOURCE_MAX_PIXELS = 750000
# The full-size rectified pair (rectified_0.png, rectified_1.png: the
# product a user downloads) is written for every method when both inputs are
# at most this size; above, for the recommended method alone (12 Mpx: 20 MB
# per pair and 3 CPU s; src/README.txt, LARGE IMAGES): --full-size all for all.
FULL_SIZE_ALL_MAX_PIXELS = 4000000
# ... at zlib level 4 (the Up filter): the file a user keeps, written once;
# on the 24 Mpx carcassonne pair 14.1 MB and 1.37 s per image against 16.9
# MB and 0.84 s at level 1, the programs' default (level 6: 13.3 MB, 3.7 s)
FULL_SIZE_COMPRESSION = 4
METHOD_FILES = ("rect.txt", "H0.txt", "H1.txt", "Pn0.txt", "Pn1.txt", "rectified_0.png", "rectified_1.png",
                "preview_0.png", "preview_1.png",
                "original_0.png", "original_1.png", "composite.png", "map0.txt", "map1.txt",
                "plain_0.png", "plain_1.png", "disparity.png", "disparity_preview.png", "lens.txt")
# The disparity (OpenCV's semi-global matcher) runs on the previews without
# their overlays (warp_epipolar --plain): its memory grows with pixels x
# disparities, and a preview needs no more (disparity --max-pixels)
DISPARITY_MAX_PIXELS = PREVIEW_MAX_PIXELS
TOP_FILES = ("input_0.png", "input_1.png", "input_0_preview.png", "input_1_preview.png",
             "matches.txt", "inliers.txt", "F.txt", "lens.txt",
             "inputs_matches.png", "algo_info.txt", "summary.json", "index.html",
             "demo_failure.txt")


class DemoFailure(Exception):
    """The chain cannot run: the message is for the user."""


def crashed(e):
    """A tool that did not refuse cleanly (status 1, or 2 for a usage error)
    but was killed by a signal or ended otherwise: a bug, for the editors."""
    return isinstance(e, epirect.ToolError) and e.returncode not in (1, 2)


class DemoCrash(Exception):
    """An executable crashed: IPOL must report a runtime error (exit 1)."""


class Progress:
    """One line per step, with its time."""

    def __init__(self):
        self.t0 = time.time()

    def step(self, name, fn, *args, **kw):
        return self._step(name, "FAILED", fn, *args, **kw)

    def optional(self, name, fn, *args, **kw):
        """A step whose refusal is a result (a figure that does not apply)."""
        return self._step(name, "not applicable", fn, *args, **kw)

    @staticmethod
    def _line(text):
        sys.stdout.write(text + "\n")  # one write: the chains run in threads
        sys.stdout.flush()

    def _step(self, name, failed, fn, *args, **kw):
        t = time.time()
        try:
            r = fn(*args, **kw)
        except epirect.ToolError as e:
            self._line("%-32s %s (%.2f s): %s" % (name, "FAILED" if crashed(e) else failed,
                                                 time.time() - t, e.message))
            raise
        self._line("%-32s ok (%.2f s)" % (name, time.time() - t))
        return r


def user_sentence(message):
    """The failure of the chain, in words a user understands."""
    m = message.split(": ", 1)[-1]
    if "matches" in m and ("at least" in m or "distinct" in m):
        return ("Too few matches for a fundamental matrix (%s): the views may differ too "
                "much in scale, angle or lighting, or may not overlap." % m)
    if "no meaningful" in m:
        return ("No epipolar geometry explains the matches better than chance (%s): the "
                "images may not show the same scene, or too few of the matches are right "
                "(a strong rotation, zoom or change of viewpoint); a lower SIFT ratio keeps "
                "fewer but surer matches." % m)
    if "degenerate" in m:
        return ("The matches do not determine the epipolar geometry (%s). Use a pair "
                "taken from two different positions of a scene that is not flat." % m)
    return "The demo could not run: %s" % message


def name_inputs(message, out, a):
    """The message with the demo's copies of the inputs (out/input_k.png) named
    by the user's files."""
    for k, src in enumerate((a.im0, a.im1)):
        copy = os.path.join(out, "input_%d.png" % k)
        side = ("left", "right")[k]
        if os.path.abspath(src) != os.path.abspath(copy):
            message = message.replace(copy, "the %s image (%s)" % (side, src))
        else:
            message = message.replace(copy, "the %s image" % side)
    for k, cam in enumerate(camera_files(a) or []):
        message = message.replace(cam, "camera file %s (%s)" % (("P0", "P1")[k], cam))
    return message


# The demo's record of what it wrote into --out: an earlier run's files are
# removed only when this manifest lists them (JSON list of relative paths)
MANIFEST = ".run_demo_manifest.json"


def demo_names():
    """Every file the demo may write into --out, relative."""
    return list(TOP_FILES) + [os.path.join(m, f) for m in ALL_METHODS for f in METHOD_FILES]


def own_path(out, rel):
    """out/rel when nothing on the way is a symbolic link (a link to another
    folder must not lead the demo outside --out), else None."""
    p = out
    for part in rel.split(os.sep):
        p = os.path.join(p, part)
        if os.path.islink(p):
            return None
    return p


def clean_previous_run(out, keep, images=()):
    """Prepare --out: remove the files an earlier run of the demo wrote there
    - those its manifest lists, regular files reached without a symbolic
    link, never one of the paths in keep (this run's inputs) - so that no
    stale result is shown.  A folder without a manifest holds no earlier run
    of the demo: a file there that the demo would write (the user's own
    index.html, say) is refused, not replaced.  An input at a name the demo
    writes is used in place only when it is image k at input_k.png or the
    demo's own file (its manifest lists it): the user's input_1.png given as
    image 0 would be replaced by image 1's copy.  Raises DemoFailure."""
    keep = [os.path.abspath(k) for k in keep if k and os.path.exists(k)]
    mpath = os.path.join(out, MANIFEST)
    listed = []
    if os.path.isfile(mpath) and not os.path.islink(mpath):
        try:
            with open(mpath, encoding="utf-8") as fh:
                listed = [n for n in json.load(fh) if isinstance(n, str) and n in demo_names()]
        except (OSError, ValueError):
            listed = []
    elif os.path.lexists(mpath):
        raise DemoFailure("The output folder %s holds a %s that is not the demo's." % (out,
                                                                                      MANIFEST))
    for n in demo_names():
        p = own_path(out, n)
        if p is None:  # writing there would follow a link out of --out
            raise DemoFailure("The output folder %s has a symbolic link where the demo writes "
                              "(%s)." % (out, n))
        if not os.path.lexists(p):
            continue
        if any(os.path.exists(p) and os.path.samefile(p, k) for k in keep):
            in_place = any(n == "input_%d.png" % k and os.path.exists(im) and
                           os.path.samefile(p, im) for k, im in enumerate(images))
            if n in listed or in_place:
                continue  # an input given in place (IPOL's input_k.png), or the demo's own
            raise DemoFailure("The input %s is in the output folder where the demo writes "
                              "its %s: give another output folder." % (p, n))
        if n in listed and os.path.isfile(p) and not os.path.islink(p):
            os.remove(p)
        else:
            raise DemoFailure("The output folder %s already holds %s, which the demo did not "
                              "write: give an empty or new folder." % (out, n))
    for base in [out] + [os.path.join(out, m) for m in ALL_METHODS]:
        # what an earlier run killed while it wrote left behind: its staged files
        for n in os.listdir(base) if os.path.isdir(base) and not os.path.islink(base) else []:
            p = os.path.join(base, n)
            if ((n.startswith(".input_") and n.endswith(".tmp.png")) or
                    (n.startswith(STAGED[0]) and n.endswith(STAGED[1]))) and \
                    os.path.isfile(p) and not os.path.islink(p):
                os.remove(p)
    for m in ALL_METHODS:
        d = os.path.join(out, m)
        if os.path.isdir(d) and not os.path.islink(d) and not os.listdir(d):
            os.rmdir(d)


LOCK = ".run_demo.lock"


def lock_folder(out):
    """An exclusive lock on out (a lock file, never through a link): a second
    demo writing into the same folder would mix the two runs' results."""
    import fcntl
    fd = os.open(os.path.join(out, LOCK), os.O_RDWR | os.O_CREAT |
                 getattr(os, "O_NOFOLLOW", 0), 0o666)
    try:
        fcntl.flock(fd, fcntl.LOCK_EX | fcntl.LOCK_NB)
    except OSError:
        os.close(fd)
        raise DemoFailure("The output folder %s is busy: another run of the demo is writing "
                          "there." % out)
    return fd


def write_manifest(out, since):
    """The demo's files in out written by this run (modified since 'since')."""
    names = []
    for n in demo_names():
        p = own_path(out, n)
        if p and os.path.isfile(p) and not os.path.islink(p) and os.path.getmtime(p) >= since:
            names.append(n)
    write_text(os.path.join(out, MANIFEST), json.dumps(names) + "\n")


def camera_files(a):
    """The camera matrix files to use, or None."""
    if a.cameras:
        return a.cameras
    if a.cameras_if_present:
        there = [os.path.exists(p) for p in a.cameras_if_present]
        if all(there):
            return a.cameras_if_present
        if any(there):
            raise DemoFailure("The calibrated method needs both camera matrices; only %s "
                              "was given." % a.cameras_if_present[there.index(True)])
    return None


def methods_to_run(method, cameras):
    if method == "all":
        return UNCALIBRATED + (["calibrated"] if cameras else [])
    if method == "calibrated" and not cameras:
        raise DemoFailure("The calibrated method needs the two 3x4 camera matrices "
                          "(text files, 3 lines of 4 numbers).")
    return [method]


def copy_inputs(t, prog, srcs, out):
    """Each src as a PNG at out/input_k.png (converted by to_png when it is
    not a PNG; used in place when it is that file).  Both are read before
    either is written: given the demo's own copies swapped (input_1.png as
    image 0), neither overwrites the other before it is read."""
    staged = []
    for k, src in enumerate(srcs):
        dst = os.path.join(out, "input_%d.png" % k)
        if not os.path.isfile(src):
            raise DemoFailure("The input image %s does not exist or is not a file." % src)
        if os.path.exists(dst) and os.path.samefile(src, dst):
            print("%-32s ok (PNG)" % ("input %d" % k))
            continue
        with open(src, "rb") as fh:
            is_png = fh.read(8) == b"\x89PNG\r\n\x1a\n"
        # a new name of its own (O_EXCL: never a file or a link already there),
        # with a new file's mode (mkstemp's is 0600)
        fd, tmp = tempfile.mkstemp(prefix=".input_%d." % k, suffix=".tmp.png", dir=out)
        try:
            mask = os.umask(0)
            os.umask(mask)
            os.fchmod(fd, 0o666 & ~mask)
            if is_png:
                with open(src, "rb") as fi, os.fdopen(fd, "wb") as fo:
                    shutil.copyfileobj(fi, fo)
                print("%-32s ok (PNG, copied)" % ("input %d" % k))
            else:
                os.close(fd)
                prog.step("to_png %d" % k, t.to_png, src, tmp)
        except BaseException:
            for p in staged + [(tmp, None)]:
                if os.path.lexists(p[0]):
                    os.remove(p[0])
            raise
        staged.append((tmp, dst))
    for tmp, dst in staged:
        os.replace(tmp, dst)


def rectify_polar(t, prog, out, entry):
    """The polar rectification: its own outputs and figures (no homography)."""
    lens = os.path.join(out, "lens.txt")
    lens = lens if os.path.exists(lens) else None  # the rows of the undistorted images
    d = os.path.join(out, "polar")
    os.makedirs(d, exist_ok=True)
    f = lambda n: os.path.join(d, n)  # noqa: E731
    srcs = [display_source(out, k) for k in (0, 1)]
    reduced = bool(srcs[0][1] or srcs[1][1])  # on display copies: a preview
    t0 = time.time()
    k = prog.step("rectify_polar", t.rectify_polar, srcs[0][0], srcs[1][0],
                  os.path.join(out, "F.txt"), os.path.join(out, "inliers.txt"),
                  f("preview_0.png"), f("preview_1.png"), None if reduced else f("map0.txt"),
                  None if reduced else f("map1.txt"), lines=LINES, composite=f("composite.png"),
                  composite_max_pixels=COMPOSITE_MAX_PIXELS, disparity=f("disparity.png"),
                  disparity_preview=f("disparity_preview.png"),
                  disparity_max_pixels=DISPARITY_MAX_PIXELS, source_size0=srcs[0][1],
                  source_size1=srcs[1][1], lens=lens)
    entry["_full"] = {"same": not reduced, "polar": True, "lens": lens}
    if lens:
        entry["lens"] = True
    seconds = time.time() - t0  # the composite included: made from the images in memory
    nan = float("nan")
    entry.update({
        "status": "ok", "error": "", "kind": "polar", "on_display_copies": reduced,
        "output_size": [int(v) for v in k["output_size0"].split()],
        "output_size1": [int(v) for v in k["output_size1"].split()],
        "rect_error_px": {"mean": nan, "rms": float(k.get("rect_error_rms_px", "nan")),
                          "max": float(k.get("rect_error_max_px", "nan"))},
        "rect_error_input_rms_px": float(k.get("rect_error_input_rms_px", "nan")),
        "orthogonality_deg": [nan, nan], "aspect_ratio": [nan, nan], "area_ratio": [nan, nan],
        "midline_length_ratio": [nan, nan],
        "disparity_range": [float(k.get("disparity_min", "nan")),
                            float(k.get("disparity_max", "nan"))],
        "min_local_scale": float(k["min_local_scale"]),
        "valid_fraction": epirect.floats(k["valid_fraction"]),
        "inliers_outside": len(epirect.read_matches(os.path.join(out, "inliers.txt"))) -
        int(k.get("inliers_located", "0")),
        "seconds": round(seconds, 4), "warnings": [],
        "disparity": {"valid_fraction": float(k["disparity_valid_fraction"]),
                      "search_range": [int(v) for v in k["disparity_search_range"].split()],
                      "matched_size": [int(v) for v in k["disparity_size"].split()],
                      "legend": epirect.floats(k["disparity_legend"]), "error": ""}
        if "disparity_valid_fraction" in k else
        {"valid_fraction": None, "error": "disparity: " + k.get("disparity_error", "")},
    })


def opencv_file(path):
    """An OpenCV calibration file (YAML or XML), by its first bytes."""
    with open(path, "rb") as fh:
        head = fh.read(5)
    return head in (b"%YAML", b"<?xml")


def rectify_one(t, prog, name, a, cameras, out, entry):
    d = os.path.join(out, name)
    os.makedirs(d, exist_ok=True)
    f = lambda n: os.path.join(d, n)  # noqa: E731
    i0, i1 = os.path.join(out, "input_0.png"), os.path.join(out, "input_1.png")
    inl = os.path.join(out, "inliers.txt")
    have_inl = os.path.exists(inl)
    t0 = time.time()
    lens = os.path.join(out, "lens.txt")
    lens = lens if name != "calibrated" and os.path.exists(lens) else None
    if name == "calibrated":
        # OpenCV's calibration files (intrinsics, extrinsics) carry the lenses
        cv = all(opencv_file(c) for c in cameras)
        k = prog.step("rectify_calibrated", t.rectify_calibrated, i0, i1, cameras[0],
                      cameras[1], f("H0.txt"), f("H1.txt"), None if cv else f("Pn0.txt"),
                      None if cv else f("Pn1.txt"), frame=a.frame,
                      matches=inl if have_inl else None, lens=f("lens.txt") if cv else None,
                      rect=f("rect.txt"))
        lens = f("lens.txt") if cv else None
    else:
        k = prog.step("rectify_" + name, t.rectify, name, i0, i1, os.path.join(out, "F.txt"),
                      inl, f("H0.txt"), f("H1.txt"), frame=a.frame, lens=lens,
                      rect=f("rect.txt"))
    # the tools downstream take the geometry (H, lens, canvas) from rect.txt
    seconds = time.time() - t0
    size = [int(v) for v in k["output_size"].split()]
    km = {}
    if have_inl:
        km = prog.step("  %s: rectify_metrics" % name, t.call, "rectify_metrics", f("rect.txt"),
                       inl)
    # the page's images at display size; the full-size pair comes later
    # (write_full_size), for the methods that need it
    srcs = [display_source(out, k) for k in (0, 1)]  # a lens is taken to their pixels
    psize = []
    for side in (0, 1):
        kw = prog.step("  %s: warp_epipolar %d" % (name, side), t.warp_epipolar,
                       srcs[side][0], f("rect.txt"), f("preview_%d.png" % side),
                       max_pixels=PREVIEW_MAX_PIXELS, source_size=srcs[side][1],
                       lines=LINES, inliers=inl if have_inl else None, side=side,
                       original=f("original_%d.png" % side),
                       original_max_pixels=PREVIEW_MAX_PIXELS,
                       plain=f("plain_%d.png" % side) if have_inl else None)
        psize.append([int(v) for v in kw["output_size"].split()])
    entry["_full"] = {"lens": lens, "same": psize[0] == size and not srcs[0][1] and
                      not srcs[1][1]}  # the preview is the full-size image
    if have_inl:
        entry["disparity"] = disparity(t, prog, out, d, size)
    if lens:
        entry["lens"] = True
    prog.step("  %s: compose_pair" % name, t.compose_pair, f("preview_0.png"),
              f("preview_1.png"), f("composite.png"), lines=LINES,
              max_pixels=COMPOSITE_MAX_PIXELS)
    entry.update({
        "status": "ok", "error": "",
        "H0": epirect.read_matrix(f("H0.txt")), "H1": epirect.read_matrix(f("H1.txt")),
        "output_size": size,
        "rect_error_px": {"mean": float(km.get("rect_error_mean_px", "nan")),
                          "rms": float(km.get("rect_error_rms_px", "nan")),
                          "max": float(km.get("rect_error_max_px", "nan"))},
        "orthogonality_deg": epirect.floats(km.get("orthogonality_deg", "nan nan")),
        "aspect_ratio": epirect.floats(km.get("aspect_ratio", "nan nan")),
        "area_ratio": epirect.floats(km.get("area_ratio", "nan nan")),
        "midline_length_ratio": epirect.floats(km.get("midline_length_ratio", "nan nan")),
        "disparity_range": [float(km.get("disparity_min", "nan")),
                            float(km.get("disparity_max", "nan"))],
        "disparity_raw": [float(km.get("disparity_raw_min", "nan")),
                          float(km.get("disparity_raw_max", "nan"))],
        "disparity_inside_fraction": float(km.get("disparity_inside_fraction", "nan")),
        "frame": a.frame,
        "frame_shift_px": float(k.get("frame_shift_px", "nan")),
        "frame_scale": float(k.get("frame_scale", "nan")),
        "inliers_outside": int(k.get("inliers_outside", "0")),
        "valid_fraction": epirect.floats(k.get("valid_fraction", "nan nan")),
        "seconds": round(seconds, 4),
        "warnings": [w for key, w in sorted(k.items()) if key.startswith("warning")],
    })
    for key in ("focal_px", "final_error_px", "iterations"):
        if key in k:
            entry[key] = float(k[key])
    for key in ("model", "solver_stop"):
        if key in k:
            entry[key] = k[key]
    if "focals_px" in k:
        entry["focals_px"] = epirect.floats(k["focals_px"])


def display_source(out, k):
    """(path, full size or None): the image a preview of image k is made from,
    its display copy when that is a reduced one."""
    full, copy = (os.path.join(out, "input_%d%s.png" % (k, x)) for x in ("", "_preview"))
    size = epirect.png_size(full)
    return (copy, list(size)) if epirect.png_size(copy) != size else (full, None)


def display_copies(t, prog, out, summary):
    """input_k_preview.png: the inputs at display size (the page, the previews)."""
    for k in (0, 1):
        src, dst = (os.path.join(out, "input_%d%s.png" % (k, x)) for x in ("", "_preview"))
        im = summary["image%d" % k]
        if im["w"] * im["h"] <= SOURCE_MAX_PIXELS:
            copy_atomic(src, dst)
        else:
            prog.step("to_png %d (display copy)" % k, t.to_png, src, dst,
                      max_pixels=SOURCE_MAX_PIXELS, compression=1)


def write_full_size(t, prog, out, name, entry):
    """The method's full-size rectified pair (with its lines and inliers), or
    its preview copied when that is the full-size image already."""
    d = os.path.join(out, name)
    f = lambda n: os.path.join(d, n)  # noqa: E731
    plan = entry["_full"]
    inl = os.path.join(out, "inliers.txt")
    if plan.get("polar") and not plan["same"]:  # its own resampling, at full size
        k = prog.step("  polar: rectify_polar (full size)", t.rectify_polar,
                      os.path.join(out, "input_0.png"), os.path.join(out, "input_1.png"),
                      os.path.join(out, "F.txt"), inl, f("rectified_0.png"),
                      f("rectified_1.png"), f("map0.txt"), f("map1.txt"), lines=LINES,
                      compression=FULL_SIZE_COMPRESSION, lens=plan.get("lens"))
        entry["output_size"] = [int(v) for v in k["output_size0"].split()]
        entry["output_size1"] = [int(v) for v in k["output_size1"].split()]
        entry["on_display_copies"] = False
        entry["full_size"] = True
        return
    for side in (0, 1):
        if plan["same"]:
            copy_atomic(f("preview_%d.png" % side), f("rectified_%d.png" % side))
            continue
        prog.step("  %s: warp_epipolar %d (full size)" % (name, side), t.warp_epipolar,
                  os.path.join(out, "input_%d.png" % side), f("rect.txt"),
                  f("rectified_%d.png" % side), lines=LINES,
                  inliers=inl if os.path.exists(inl) else None, side=side,
                  compression=FULL_SIZE_COMPRESSION)
    entry["full_size"] = True


def full_size_methods(a, summary):
    """The methods whose full-size pair is written: all when the inputs are
    small (or --full-size all), else the recommended one alone."""
    ok = [n for n, m in summary["methods"].items() if m["status"] == "ok" and "_full" in m]
    pixels = max(summary["image%d" % k]["w"] * summary["image%d" % k]["h"] for k in (0, 1))
    if a.full_size == "all" or pixels <= FULL_SIZE_ALL_MAX_PIXELS:
        return ok
    rec = (summary.get("recommendation") or {}).get("method")
    return [rec] if rec in ok else []


def disparity(t, prog, out, d, size):
    """The semi-global matcher on the rectified previews without overlays
    (then removed): its preview and figures, or the reason it could not run;
    the rectification, the lenses and the original sizes from rect.txt."""
    f = lambda n: os.path.join(d, n)  # noqa: E731
    try:
        k = prog.optional("  %s: disparity" % os.path.basename(d), t.call, "disparity",
                          f("plain_0.png"), f("plain_1.png"), f("rect.txt"),
                          os.path.join(out, "inliers.txt"), f("disparity.png"),
                          preview=f("disparity_preview.png"), max_pixels=DISPARITY_MAX_PIXELS,
                          rectified_size=list(size))
        legend = epirect.floats(k["legend"])
        return {"valid_fraction": float(k["valid_fraction"]),
                "search_range": [int(v) for v in k["search_range"].split()],
                "matched_size": [int(v) for v in k["matched_size"].split()],
                "legend": legend, "error": ""}
    except epirect.ToolError as e:
        if crashed(e):
            raise
        return {"valid_fraction": None, "error": e.message}
    finally:
        for side in (0, 1):
            if os.path.exists(f("plain_%d.png" % side)):
                os.remove(f("plain_%d.png" % side))


def match_and_fit(t, prog, a, out, summary, need_f):
    """SIFT matches and the fundamental matrix, in one process (rectify_pair
    --method none: sift_match and orsa_fundamental without their files read
    back); the keys of both."""
    f = lambda n: os.path.join(out, n)  # noqa: E731
    est = a.distortion == "estimate"
    try:
        k = prog.step("rectify_pair (matches, F)", t.rectify_pair, f("input_0.png"),
                      f("input_1.png"), method="none", ratio=a.ratio,
                      max_pixels=a.match_max_pixels or None, precision=a.precision,
                      distortion="auto" if est else None, matches=f("matches.txt"),
                      inliers=f("inliers.txt"), F=f("F.txt"),
                      lens=f("lens.txt") if est else None)
        summary["matches"] = int(k["matches"])
        for i in (0, 1):
            summary["matched_size%d" % i] = epirect.floats(k.get("matched_size%d" % i, ""))
        lams = epirect.floats(k.get("lens_lambda", "0 0"))
        lam = lams[0] if lams[0] != 0 else lams[-1]
        summary["lens"] = {"lambda": lam, "lambdas": lams, "displacement_px": epirect.floats(
            k.get("lens_displacement_px", "0 0")), "log10_nfa": epirect.floats(
            k.get("lens_log10_nfa", "nan nan")),
            "search_lambda": epirect.floats(k.get("lens_search_lambda", "0"))[0],
            "min_gain": epirect.floats(k.get("lens_min_gain", "nan"))[0]} if est else None
        if est and lam == 0:
            os.remove(f("lens.txt"))  # pinhole: today's files, no lens to pass on
        return k
    except epirect.ToolError as e:
        if need_f or crashed(e):  # the calibrated method alone does not need F
            raise
        summary["matches"] = 0
        return {}


def draw_matches(t, prog, out):
    """The input pair with all matches (outliers red, inliers green)."""
    f = lambda n: os.path.join(out, n)  # noqa: E731
    src = [display_source(out, k) for k in (0, 1)]
    prog.step("compose_pair (inputs)", t.compose_pair, src[0][0], src[1][0],
              f("inputs_matches.png"), matches=f("matches.txt"), inliers=f("inliers.txt"),
              max_pixels=COMPOSITE_MAX_PIXELS, size0=src[0][1], size1=src[1][1])


def algo_info(summary, messages):
    """key=value lines for IPOL: figures, <method>_ok = 1 | 0 (the results'
    visibility conditions), message (warnings and refusals, one line)."""
    s = summary
    rec = s.get("recommendation") or {}
    items = [("recommended", rec.get("method") or "none"),
             ("matches", s["matches"]), ("inliers", s["inliers"]),
             ("precision_px", s["precision_px"]), ("log10_nfa", s["log10_nfa"]),
             ("final_log10_nfa", s["final_log10_nfa"]),
             ("epipole0", s["epipole0"]), ("epipole1", s["epipole1"])]
    for n in ALL_METHODS:
        m = s["methods"].get(n)
        items.append((n + "_ok", 1 if m and m["status"] == "ok" else 0))
        items.append((n + "_full", 1 if m and m.get("full_size") else 0))
        items.append((n + "_disparity_ok", 1 if m and m["status"] == "ok" and
                      (m.get("disparity") or {}).get("valid_fraction") is not None else 0))
        if not m:
            continue
        items.append((n + "_status", m["status"]))
        items.append((n + "_verdict", (m.get("verdict") or {}).get("level", "unusable")))
        if m["status"] == "ok":
            items.append((n + "_rect_error_rms_px", "%.6g" % m["rect_error_px"]["rms"]))
            items.append((n + "_output_size", "%d %d" % tuple(m["output_size"])))
        else:
            items.append((n + "_error", m["error"]))
    items.append(("message", " ".join(messages)))
    return "".join("%s=%s\n" % (k, str(v).replace("\n", " ")) for k, v in items)


def messages_of(summary):
    """The sentences of the page's message: refusals and warnings."""
    rec = summary.get("recommendation") or {}
    out = ["Recommended: %s (%s)." % (page.TITLES[rec["method"]], rec["reason"])
           if rec.get("method") else rec.get("reason", "").capitalize() + "."] if rec else []
    for n, m in summary["methods"].items():
        if m["status"] != "ok":
            out.append("%s: %s." % (page.TITLES[n], m["error"].split(": ", 1)[-1]))
        for w in m.get("warnings", []):
            out.append("%s: %s." % (page.TITLES[n], w))
    ms = summary["methods"]
    if ms and all(m["status"] != "ok" for m in ms.values()):
        out.insert(0, "No method could rectify this pair.")
    elif ms.get("polar", {}).get("status") == "ok" and len(ms) > 1 and \
            all(m["status"] != "ok" for n, m in ms.items() if n != "polar"):
        out.insert(0, "No homography can rectify this pair: the polar rectification is shown.")
    return out


def json_safe(v):
    """The summary as strict JSON: an undefined figure (NaN, infinity) is null."""
    if isinstance(v, float) and not math.isfinite(v):
        return None
    if isinstance(v, dict):
        return {k: json_safe(x) for k, x in v.items()}
    if isinstance(v, (list, tuple)):
        return [json_safe(x) for x in v]
    return v


# The demo's own temporary files in --out: a name of its own (mkstemp,
# O_EXCL: never a file or a link already there), renamed onto the target
# when whole; the next run removes those a killed run left behind
STAGED = (".run_demo.", ".tmp")


def write_atomic(path, fill):
    """The file at path written whole or not at all: fill(binary file) writes
    a staged copy beside it, renamed over path when it succeeded (a full disk
    leaves the previous file as it was, not a truncated one); never through
    a symbolic link (the rename replaces a link, it does not follow it)."""
    d, name = os.path.split(path)
    fd, tmp = tempfile.mkstemp(prefix=STAGED[0] + name + ".", suffix=STAGED[1], dir=d or ".")
    try:
        mask = os.umask(0)
        os.umask(mask)
        os.fchmod(fd, 0o666 & ~mask)
        with os.fdopen(fd, "wb") as fh:
            fill(fh)
        os.replace(tmp, path)
    except BaseException:
        if os.path.lexists(tmp):
            os.remove(tmp)
        raise


def write_text(path, text):
    """text into path, atomically (write_atomic)."""
    write_atomic(path, lambda fh: fh.write(text.encode("utf-8")))


def copy_atomic(src, dst):
    """src copied to dst, atomically (write_atomic)."""
    with open(src, "rb") as fi:
        write_atomic(dst, lambda fo: shutil.copyfileobj(fi, fo))


def stop_on_signals(t):
    """SIGTERM, SIGINT, SIGHUP: the running executables are ended (and no
    other started) before the demo exits with 128 + the signal's number."""
    def handler(signum, frame):
        t.stop(signum)
        raise Stopped(signum)
    for sig in (signal.SIGTERM, signal.SIGINT, signal.SIGHUP):
        signal.signal(sig, handler)


class Stopped(BaseException):
    """A signal stopped the run (BaseException: no handler of errors takes it)."""

    def __init__(self, signum):
        BaseException.__init__(self, "stopped by signal %d" % signum)
        self.signum = signum


def run(a, out):
    """The chain; raises DemoFailure, epirect.ToolError or OSError when it cannot run."""
    t = epirect.Tools(a.bin)
    f = lambda n: os.path.join(out, n)  # noqa: E731
    prog = Progress()
    cameras = camera_files(a)
    methods = methods_to_run(a.method, cameras)
    summary = {"methods": {}}
    stop_on_signals(t)
    copy_inputs(t, prog, (a.im0, a.im1), out)
    for k in (0, 1):
        w, h = epirect.png_size(f("input_%d.png" % k))
        summary["image%d" % k] = {"w": w, "h": h}
    display_copies(t, prog, out, summary)
    kf = match_and_fit(t, prog, a, out, summary, any(m != "calibrated" for m in methods))
    summary["inliers"] = int(kf.get("inliers", 0))
    summary["F"] = epirect.read_matrix(f("F.txt")) if os.path.exists(f("F.txt")) else None
    summary["epipole0"] = kf.get("epipole0")
    summary["epipole1"] = kf.get("epipole1")
    summary["precision_px"] = float(kf.get("precision_px", "nan"))
    summary["rows_uncertainty_px"] = float(kf.get("rows_uncertainty_px", "nan"))
    summary["rows_uncertainty_corner_px"] = float(kf.get("rows_uncertainty_corner_px", "nan"))
    summary["log10_nfa"] = float(kf.get("log10_nfa", "nan"))
    summary["final_log10_nfa"] = float(kf.get("final_log10_nfa", "nan"))
    if os.path.exists(f("inliers.txt")):
        draw_matches(t, prog, out)
    def one(name):
        entry = summary["methods"][name]
        try:
            if name == "polar":
                rectify_polar(t, prog, out, entry)
            else:
                rectify_one(t, prog, name, a, cameras, out, entry)
        except epirect.ToolError as e:
            entry["error"] = e.message
            if crashed(e):
                crashes.append(e)

    crashes = []
    for name in methods:  # the order of the page, whatever finishes first
        summary["methods"][name] = {"status": "failed", "error": ""}
    pixels = max(summary["image%d" % k]["w"] * summary["image%d" % k]["h"] for k in (0, 1))
    workers = CHAINS_IN_PARALLEL if pixels <= PARALLEL_MAX_PIXELS else 1
    with concurrent.futures.ThreadPoolExecutor(max_workers=workers) as pool:
        list(pool.map(one, methods))
    for m in summary["methods"].values():  # the inputs as the user knows them
        m["error"] = name_inputs(m.get("error", ""), out, a)
    verdict.judge(summary)
    for name in full_size_methods(a, summary):
        try:
            write_full_size(t, prog, out, name, summary["methods"][name])
        except epirect.ToolError as e:
            summary["methods"][name]["full_size_error"] = name_inputs(e.message, out, a)
            if crashed(e):
                crashes.append(e)
    for m in summary["methods"].values():
        m.pop("_full", None)
        m.setdefault("full_size", False)
    messages = messages_of(summary)
    summary["messages"] = messages
    write_text(f("summary.json"), json.dumps(json_safe(summary), indent=1, allow_nan=False)
               + "\n")
    write_text(f("algo_info.txt"), algo_info(summary, messages))
    write_text(f("index.html"), page.render(out, summary, LINES))
    print("%-32s %.2f s" % ("total", time.time() - prog.t0))
    print("results: %s" % os.path.abspath(f("index.html")))
    if crashes:
        raise DemoCrash(crashes[0].message)


class ArgumentFailure(Exception):
    """A bad command line under --ipol: a demo failure, not a usage error."""


class Parser(argparse.ArgumentParser):
    """With --ipol, a bad value (IPOL passes the user's parameters) is a
    DemoFailure-like refusal: demo_failure.txt and exit 0, nothing else."""

    def __init__(self, ipol, **kw):
        super().__init__(**kw)
        self.ipol = ipol

    def error(self, message):
        if self.ipol:
            raise ArgumentFailure(message)
        super().error(message)


# The DDL's ranges (ipol_description.json), checked under --ipol
IPOL_RANGES = {"ratio": (0.5, 0.95), "precision": (0.0, 10.0)}


def parse_args(argv):
    argv = sys.argv[1:] if argv is None else argv
    ap = Parser("--ipol" in argv, description="Epipolar rectification demo")
    ap.add_argument("im0")
    ap.add_argument("im1")
    ap.add_argument("--out", required=True)
    ap.add_argument("--method", default="all", choices=["all"] + ALL_METHODS,
                    help="all: every uncalibrated method, polar included (and calibrated "
                         "with camera matrices)")
    cams = ap.add_mutually_exclusive_group()
    cams.add_argument("--cameras", nargs=2, metavar=("P0.txt", "P1.txt"))
    cams.add_argument("--cameras-if-present", nargs=2, metavar=("P0.txt", "P1.txt"),
                      help="camera matrices used when both files exist (IPOL's optional inputs)")
    ap.add_argument("--ratio", type=float, default=0.8,
                    help="SIFT ratio (default 0.8: the default pair needs it)")
    ap.add_argument("--precision", type=float, default=0.0)
    ap.add_argument("--distortion", default="estimate", choices=["estimate", "none"],
                    help="lens distortion: estimate (default; a radial model with F, kept "
                         "only when the matches call for it) or none (pinhole cameras)")
    ap.add_argument("--frame", default="valid", choices=["full", "valid", "input"],
                    help="framing of the rectified pair (default valid: every inlier, "
                         "no black border where possible, at the content's resolution)")
    ap.add_argument("--full-size", default="auto", choices=["auto", "all"],
                    help="the full-size rectified pairs: auto (default) for every method when "
                         "the inputs are at most %d Mpx, else for the recommended one; all: "
                         "for every method" % (FULL_SIZE_ALL_MAX_PIXELS // 1000000))
    ap.add_argument("--match-max-pixels", type=float, default=MATCH_MAX_PIXELS,
                    help="match on copies reduced to this many pixels per image "
                         "(default %d; 0: full size)" % MATCH_MAX_PIXELS)
    ap.add_argument("--bin", default=None)
    ap.add_argument("--ipol", action="store_true",
                    help="IPOL's convention: a failure is demo_failure.txt and exit status 0")
    a = ap.parse_args(argv)
    if a.ipol:
        for k, (lo, hi) in IPOL_RANGES.items():
            v = getattr(a, k)
            if not (lo <= v <= hi):
                raise ArgumentFailure("argument --%s: %g is outside [%g, %g]" % (k, v, lo, hi))
    return a


def refuse_arguments(argv, message):
    """--ipol with a bad parameter: the sentence into demo_failure.txt of the
    --out folder the run line gives (IPOL's work folder), exit 0."""
    out = argv[argv.index("--out") + 1] if "--out" in argv[:-1] else "."
    msg = "A parameter of the demo is not valid (%s)." % message
    try:
        if not os.path.isdir(out):
            out = "."
        write_text(os.path.join(out, "demo_failure.txt"), msg + "\n")
    except OSError as e:
        print("run_demo: %s (%s)" % (msg, e.strerror), file=sys.stderr)
    print("demo failed: %s" % msg)
    return 0


def main(argv=None):
    argv = sys.argv[1:] if argv is None else argv
    try:
        a = parse_args(argv)
    except ArgumentFailure as e:
        return refuse_arguments(argv, str(e))
    out = a.out
    since = time.time() - 1  # the manifest's clock (file times may be coarse)
    try:
        os.makedirs(out, exist_ok=True)
        lock = lock_folder(out)  # held until the process ends
        clean_previous_run(out, [a.im0, a.im1] + list(a.cameras or []) +
                           list(a.cameras_if_present or []), images=(a.im0, a.im1))
        # from here on every demo name in the folder is this run's: said before
        # the first is written, so that a run killed (SIGKILL) before its end
        # leaves no file the next run would refuse as the user's
        write_text(os.path.join(out, MANIFEST), json.dumps(demo_names()) + "\n")
    except OSError as e:
        print("run_demo: cannot use the output folder %r: %s" % (out, e.strerror),
              file=sys.stderr)
        return 0 if a.ipol else 1
    except DemoFailure as e:  # nothing of the user's is touched: said, not written
        print("run_demo: %s" % e, file=sys.stderr)
        return 0 if a.ipol else 1
    try:
        return run_and_record(a, out, since)
    except Stopped as e:  # its executables are ended: nothing runs after the demo
        name = signal.Signals(e.signum).name
        print("run_demo: stopped by %s" % name, file=sys.stderr)
        try:  # the folder says it too: its results are those of a cut run
            write_text(os.path.join(out, "demo_failure.txt"), "The run was stopped by %s "
                       "before it finished: the results in this folder are incomplete.\n" % name)
        except OSError:
            pass
        return 128 + e.signum
    finally:
        try:
            write_manifest(out, since)
        except OSError:
            pass
        os.close(lock)


def run_and_record(a, out, since):
    """The run proper (main's second half): the exit status."""
    try:
        run(a, out)
        return 0
    except DemoCrash as e:  # the page is written; IPOL must still see the crash
        print("run_demo: an executable crashed: %s" % e, file=sys.stderr)
        return 1
    except epirect.ToolError as e:
        if crashed(e):
            print("run_demo: an executable crashed: %s" % e.message, file=sys.stderr)
            return 1
        msg = user_sentence(e.message)
    except (DemoFailure, OSError, ValueError) as e:
        msg = str(e) if isinstance(e, DemoFailure) else user_sentence(str(e))
    except Exception as e:  # a bug of the demo itself: a runtime error for IPOL too
        print("run_demo: unexpected error (%s: %s)" % (type(e).__name__, e), file=sys.stderr)
        return 1
    msg = name_inputs(msg, out, a)
    try:
        write_text(os.path.join(out, "demo_failure.txt"), msg + "\n")
        print("demo failed: %s" % msg)
    except OSError as e:
        print("run_demo: %s (and demo_failure.txt cannot be written: %s)" % (msg, e.strerror),
              file=sys.stderr)
    return 0 if a.ipol else 1


if __name__ == "__main__":
    sys.exit(main())
