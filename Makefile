# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
# Epipolar rectification - build, test and demo.
#
#   make            build every executable into bin/
#   make demo       run the demo on the embedded default pair
#   make test       build and run the test suite
#   make NAME       build one executable, e.g. make sift_match
#
# Missing Debian packages are installed first by scripts/install_deps.sh.

CC      ?= cc
CXX     ?= c++
# Debian's own Python (its apt packages: matplotlib for the figures), else any
PYTHON  ?= $(shell test -x /usr/bin/python3 && echo /usr/bin/python3 || echo python3)
CFLAGS   = -std=c99 -Wall -Wextra -pedantic -O2
CXXFLAGS = -std=c++17 -Wall -Wextra -O2

# Libraries, found with pkg-config.  Debian ships opencv4.pc only in the big
# libopencv-dev (Qt, VTK...), and Ceres has no .pc file: both fall back to
# their standard Debian locations.  Recursive (=) variables: evaluated after
# the dependencies are installed.
PNG_CFLAGS = $(shell pkg-config --cflags libpng)
PNG_LIBS   = $(shell pkg-config --libs libpng) -lm
CV_CFLAGS  = $(shell pkg-config --cflags opencv4 2>/dev/null || echo -I/usr/include/opencv4)
CV_LIBS    = -lopencv_features2d -lopencv_imgcodecs -lopencv_core
CERES_CFLAGS = $(shell pkg-config --cflags eigen3 2>/dev/null || echo -I/usr/include/eigen3)
CERES_LIBS = -lceres -lglog

# Executables: those of C only, and those that link the OpenCV shim.
C_PROGS  = fit_fundamental warp_epipolar compose_pair rectify_hartley rectify_loop_zhang \
           rectify_gluckman rectify_metrics rectify_calibrated
CV_PROGS = to_png
CERES_PROGS = orsa_fundamental rectify_quasi_euclidean
PROGS    = $(C_PROGS) sift_match $(CV_PROGS) $(CERES_PROGS)

LIB_SRC = er_error.c er_image.c er_io.c er_png.c er_cli.c er_nn.c er_linalg.c \
          er_rng.c er_fundamental.c er_homography.c er_orsa.c er_fund_estimate.c \
          er_warp.c er_draw.c er_rectify.c er_hartley.c er_loop_zhang.c \
          er_gluckman.c er_rect_cli.c er_metrics.c er_outputs.c \
          er_quasi_euclidean.c er_calibrated.c er_reduce.c
LIB_OBJ = $(LIB_SRC:%.c=build/%.o)
SHIM_OBJ = build/er_opencv.o
CERES_OBJ = build/er_ceres.o

TESTS = test_png test_io test_cli test_linalg test_reduce test_fundamental test_orsa test_rectify test_quasi_euclidean test_calibrated tool_warp

HAVE_DEPS := $(shell pkg-config --exists libpng 2>/dev/null && \
	test -f /usr/include/opencv4/opencv2/features2d.hpp && \
	test -f /usr/include/ceres/ceres.h && command -v $(CXX) >/dev/null && echo yes)

# what the full test suite and the figures need besides (chromium for the
# results page, matplotlib for the plots): installed by make test / figures
HAVE_TEST_DEPS := $(shell command -v chromium >/dev/null && \
	$(PYTHON) -c 'import matplotlib' 2>/dev/null && echo yes)

.PHONY: all deps test-deps demo test figures clean $(PROGS)

all: $(PROGS:%=bin/%)

deps:
ifneq ($(HAVE_DEPS),yes)
	sh scripts/install_deps.sh
endif

test-deps:
ifneq ($(HAVE_TEST_DEPS),yes)
	sh scripts/install_deps.sh --test
endif

$(PROGS): %: bin/%

build/%.o: src/%.c src/*.h | deps build
	$(CC) $(CFLAGS) $(PNG_CFLAGS) -Isrc -c $< -o $@

build/er_opencv.o: src/er_opencv.cpp src/er_sift.h src/er_decode.h src/er_error.h src/er_image.h | deps build
	$(CXX) $(CXXFLAGS) -pthread $(CV_CFLAGS) -Isrc -c $< -o $@

# the same shim without image decoding: sift_match does not load imgcodecs
build/er_opencv_sift.o: src/er_opencv.cpp src/er_sift.h src/er_error.h src/er_image.h | deps build
	$(CXX) $(CXXFLAGS) -pthread -DER_OPENCV_SIFT_ONLY $(CV_CFLAGS) -Isrc -c $< -o $@

bin/sift_match: build/sift_match.o build/er_opencv_sift.o build/liber.a | bin
	$(CXX) $^ $(PNG_LIBS) -lopencv_features2d -lopencv_core -pthread -o $@

build/liber.a: $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $^

$(C_PROGS:%=bin/%): bin/%: build/%.o build/liber.a | bin
	$(CC) $(CFLAGS) $^ $(PNG_LIBS) -pthread -o $@

build/er_ceres.o: src/er_ceres.cpp src/*.h | deps build
	$(CXX) $(CXXFLAGS) $(CERES_CFLAGS) -Isrc -c $< -o $@

$(CERES_PROGS:%=bin/%): bin/%: build/%.o $(CERES_OBJ) build/liber.a | bin
	$(CXX) $^ $(PNG_LIBS) $(CERES_LIBS) -o $@

$(CV_PROGS:%=bin/%): bin/%: build/%.o $(SHIM_OBJ) build/liber.a | bin
	$(CXX) $^ $(PNG_LIBS) $(CV_LIBS) -pthread -o $@

build/test_%: tests/test_%.c tests/*.h $(CERES_OBJ) build/liber.a | build
	$(CC) $(CFLAGS) $(PNG_CFLAGS) -Isrc -Itests -c $< -o $@.o
	$(CXX) $@.o $(CERES_OBJ) build/liber.a $(PNG_LIBS) $(CERES_LIBS) -lz -pthread -o $@

build/tool_%: tests/tool_%.c build/liber.a | build
	$(CC) $(CFLAGS) $(PNG_CFLAGS) -Isrc $< build/liber.a $(PNG_LIBS) -pthread -o $@

build bin:
	mkdir -p $@

test: all $(TESTS:%=build/%) | test-deps
	$(PYTHON) tests/run_tests.py

demo: all
	$(PYTHON) demo/run_demo.py demo/data/books/left.png demo/data/books/right.png \
	    --out demo_output/books
	$(PYTHON) demo/run_demo.py demo/data/chessboard/left01.png demo/data/chessboard/right01.png \
	    --cameras demo/data/chessboard/P1.txt demo/data/chessboard/P2.txt --out demo_output/chessboard
	@echo "demo results: $(CURDIR)/demo_output/books/index.html"
	@echo "              $(CURDIR)/demo_output/chessboard/index.html"

figures: all | test-deps
	$(PYTHON) scripts/figures.py --out figures
	@echo "figures: $(CURDIR)/figures/REPORT.md"

clean:
	rm -rf build bin
