# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
# Epipolar rectification - build, test and demo.
#
#   make            build every executable into bin/
#   make demo       run the demo on the embedded default pair
#   make test       build and run the test suite
#   make NAME       build one executable, e.g. make sift_match
#
# Missing Debian packages are installed first by scripts/install_deps.sh.

# Where objects and executables go (the sanitizer build uses its own).
B      ?= build
BINDIR ?= bin

CC      ?= cc
CXX     ?= c++
# Debian's own Python (its apt packages: matplotlib for the figures), else any
PYTHON  ?= $(shell test -x /usr/bin/python3 && echo /usr/bin/python3 || echo python3)
# -MMD -MP: each object's header dependencies, written beside it (.d) and
# included below, so that touching a header rebuilds what includes it only
CFLAGS   = -std=c99 -Wall -Wextra -pedantic -O2 -MMD -MP $(SAN_FLAGS)
CXXFLAGS = -std=c++17 -Wall -Wextra -O2 -MMD -MP $(SAN_FLAGS)
LDFLAGS  = $(SAN_FLAGS)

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

# The layers of src/ (src/README.txt, ARCHITECTURE): lib (numerics and images,
# C99, no I/O, no solver), io (PNG, text formats, output files), cli (option
# parsing, printing, the mains), glue (the C++ behind C headers: OpenCV,
# Ceres).  Each layer is compiled seeing only the headers it may include:
# lib sees lib; io sees lib and io; glue sees lib, io and glue; cli sees all.
LIB_SRC  = $(notdir $(wildcard src/lib/*.c))
IO_SRC   = $(notdir $(wildcard src/io/*.c))
CLI_LIB_SRC = er_cli.c er_rect_cli.c er_stage_cli.c er_warp_cli.c
LIB_OBJ  = $(LIB_SRC:%.c=$(B)/lib/%.o)
IO_OBJ   = $(IO_SRC:%.c=$(B)/io/%.o)
CLI_OBJ  = $(CLI_LIB_SRC:%.c=$(B)/cli/%.o)
LIBS_A   = $(B)/libercli.a $(B)/liberio.a $(B)/liber.a

# Executables, and the glue each one links besides the three libraries.
C_PROGS  = fit_fundamental warp_epipolar compose_pair rectify_hartley rectify_loop_zhang \
           rectify_gluckman rectify_metrics rectify_points
GLUE_PROGS = sift_match to_png orsa_fundamental rectify_quasi_euclidean disparity \
             rectify_calibrated rectify_polar rectify_pair
PROGS    = $(C_PROGS) $(GLUE_PROGS)
GLUE_sift_match = $(B)/glue/er_opencv_sift.o
LIBS_sift_match = -lopencv_features2d -lopencv_flann -lopencv_core -pthread
GLUE_to_png = $(B)/glue/er_opencv_decode.o
LIBS_to_png = -lopencv_imgcodecs -lopencv_core -pthread
GLUE_orsa_fundamental = $(B)/glue/er_ceres_refine.o
LIBS_orsa_fundamental = $(CERES_LIBS)
GLUE_rectify_calibrated = $(B)/glue/er_opencv_calib.o
LIBS_rectify_calibrated = -lopencv_core -pthread
GLUE_rectify_polar = $(B)/glue/er_opencv_sgbm.o
LIBS_rectify_polar = -lopencv_calib3d -lopencv_core -pthread
GLUE_disparity = $(B)/glue/er_opencv_sgbm.o
LIBS_disparity = -lopencv_calib3d -lopencv_core -pthread
GLUE_rectify_pair = $(B)/glue/er_opencv_sift.o $(B)/glue/er_ceres_refine.o $(B)/glue/er_ceres_qe.o
LIBS_rectify_pair = -lopencv_features2d -lopencv_flann -lopencv_core $(CERES_LIBS) -pthread
GLUE_rectify_quasi_euclidean = $(B)/glue/er_ceres_qe.o
LIBS_rectify_quasi_euclidean = $(CERES_LIBS)

INC_LIB  = -Isrc/lib
INC_IO   = -Isrc/lib -Isrc/io
INC_GLUE = -Isrc/lib -Isrc/io -Isrc/glue
INC_ALL  = -Isrc/lib -Isrc/io -Isrc/glue -Isrc/cli

# C test programs: one per library module, and those of io and cli; the
# ones that need a solver link its glue.
TESTS = test_png test_io test_rectfile test_cli test_linalg test_reduce test_fundamental test_orsa test_fund_robust test_lens \
        test_rectify test_quasi_euclidean test_calibrated test_warp test_draw test_compose test_parallel test_nn \
        test_homography test_rng test_metrics test_lib_plain test_polar_warp tool_warp
GLUE_test_quasi_euclidean = $(B)/glue/er_ceres_qe.o
GLUE_test_fundamental = $(B)/glue/er_ceres_refine.o

HAVE_DEPS := $(shell pkg-config --exists libpng 2>/dev/null && \
	test -f /usr/include/opencv4/opencv2/features2d.hpp && \
	test -f /usr/include/opencv4/opencv2/calib3d.hpp && \
	test -f /usr/include/ceres/ceres.h && command -v $(CXX) >/dev/null && echo yes)

# what the full test suite and the figures need besides (chromium for the
# results page, matplotlib for the plots): installed by make test / figures
HAVE_TEST_DEPS := $(shell command -v chromium >/dev/null && \
	$(PYTHON) -c 'import matplotlib' 2>/dev/null && echo yes)

.PHONY: all deps test-deps fuzz-deps demo test figures help clean sanitize fuzz $(PROGS)

all: $(PROGS:%=$(BINDIR)/%) $(B)/liber.so

deps:
ifneq ($(HAVE_DEPS),yes)
	sh scripts/install_deps.sh
endif

test-deps:
ifneq ($(HAVE_TEST_DEPS),yes)
	sh scripts/install_deps.sh --test
endif

$(PROGS): %: $(BINDIR)/%

$(B)/lib/%.o: src/lib/%.c | deps
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(INC_LIB) -c $< -o $@

# the resampling kernels and the levels' blur: -O3 vectorises their
# coordinate, prefilter and blur loops (scripts/bench_warp.py: bicubic 0.22
# -> 0.18 s at 12 Mpx); the same IEEE arithmetic (no -ffast-math, no
# contraction under -std=c99)
$(B)/lib/er_warp.o $(B)/lib/er_warp_levels.o $(B)/lib/er_subpixel.o: CFLAGS += -O3

$(B)/io/%.o: src/io/%.c | deps
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(PNG_CFLAGS) $(INC_IO) -c $< -o $@

$(B)/cli/%.o: src/cli/%.c | deps
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) $(PNG_CFLAGS) $(INC_ALL) -c $< -o $@

$(B)/glue/er_opencv_%.o: src/glue/er_opencv_%.cpp | deps
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) -pthread $(CV_CFLAGS) $(INC_GLUE) -c $< -o $@

$(B)/glue/er_ceres_%.o: src/glue/er_ceres_%.cpp | deps
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS) $(CERES_CFLAGS) $(INC_GLUE) -c $< -o $@

$(B)/liber.a: $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $^

# The library's shared form, for a foreign caller (Python's ctypes,
# demo/epirect/capi.py; er_flat.h): the same sources, position-independent
$(B)/pic/%.o: src/lib/%.c | deps
	@mkdir -p $(@D)
	$(CC) $(CFLAGS) -fPIC $(INC_LIB) -c $< -o $@
$(B)/pic/er_warp.o $(B)/pic/er_warp_levels.o $(B)/pic/er_subpixel.o: CFLAGS += -O3
$(B)/liber.so: $(LIB_SRC:%.c=$(B)/pic/%.o)
	$(CC) $(LDFLAGS) -shared $^ -lm -pthread -o $@

$(B)/liberio.a: $(IO_OBJ)
	rm -f $@
	ar rcs $@ $^

$(B)/libercli.a: $(CLI_OBJ)
	rm -f $@
	ar rcs $@ $^

$(C_PROGS:%=$(BINDIR)/%): $(BINDIR)/%: $(B)/cli/%.o $(LIBS_A) | $(BINDIR)
	$(CC) $(LDFLAGS) $^ $(PNG_LIBS) -pthread -o $@

.SECONDEXPANSION:
$(GLUE_PROGS:%=$(BINDIR)/%): $(BINDIR)/%: $(B)/cli/%.o $$(GLUE_$$*) $(LIBS_A) | $(BINDIR)
	$(CXX) $(LDFLAGS) $^ $(PNG_LIBS) $(LIBS_$*) -o $@

# test_lib_plain links the algorithm library alone, with the C compiler and
# the maths library: no libpng, no OpenCV, no Ceres, no glog
$(B)/test_lib_plain: tests/test_lib_plain.c $(B)/liber.a | $(B)
	$(CC) $(CFLAGS) $(INC_LIB) -Itests $< $(B)/liber.a -lm -pthread -o $@

$(B)/test_%: tests/test_%.c $$(GLUE_test_$$*) $(LIBS_A) | $(B)
	$(CC) $(CFLAGS) $(PNG_CFLAGS) $(INC_ALL) -Itests -DER_TESTS_DIR=\"$(CURDIR)/tests\" -c $< -o $@.o
	$(if $(GLUE_test_$*),$(CXX),$(CC)) $(LDFLAGS) $@.o $(GLUE_test_$*) $(LIBS_A) $(PNG_LIBS) \
	    $(if $(GLUE_test_$*),$(CERES_LIBS)) -lz -pthread -o $@

$(B)/tool_%: tests/tool_%.c $(LIBS_A) | $(B)
	$(CC) $(CFLAGS) $(PNG_CFLAGS) $(INC_ALL) $< $(LIBS_A) $(PNG_LIBS) -pthread -o $@

$(B) $(BINDIR):
	mkdir -p $@

test: all $(TESTS:%=$(B)/%) | test-deps
	$(PYTHON) tests/run_tests.py

demo: all
	$(PYTHON) demo/run_demo.py demo/data/books/left.png demo/data/books/right.png \
	    --out demo_output/books
	$(PYTHON) demo/run_demo.py demo/data/chessboard/left01.png demo/data/chessboard/right01.png \
	    --cameras demo/data/chessboard/P1.txt demo/data/chessboard/P2.txt --out demo_output/chessboard
	@echo "demo results: $(CURDIR)/demo_output/books/index.html"
	@echo "              $(CURDIR)/demo_output/chessboard/index.html"

# Every executable's reference, generated from its declaration (its --help)
help: all
	@for p in $(PROGS); do echo "==== $$p"; $(BINDIR)/$$p --help || exit 1; echo; done

figures: all | test-deps
	$(PYTHON) scripts/figures.py --out figures
	@echo "figures: $(CURDIR)/figures/REPORT.md"

# The whole suite again on executables and C tests built with AddressSanitizer
# and UndefinedBehaviorSanitizer (any report fails the test that triggered it).
SAN = -fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g
ASAN_ENV = ASAN_OPTIONS=detect_leaks=1:abort_on_error=0:exitcode=99 \
	LSAN_OPTIONS=suppressions=$(CURDIR)/tests/lsan.supp:print_suppressions=0 \
	UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1:exitcode=99
sanitize: | test-deps
	$(MAKE) B=build/asan BINDIR=build/asan/bin SAN_FLAGS="$(SAN)" all \
	    $(TESTS:%=build/asan/%)
	$(ASAN_ENV) ER_BIN=$(CURDIR)/build/asan/bin ER_BUILD=$(CURDIR)/build/asan \
	    $(PYTHON) tests/run_tests.py

# libFuzzer harnesses (tests/fuzz/, clang) over the PNG reader, the text
# readers, the option parser, the warp (any homography and size) and the
# rectifiers and the F pipeline (any F and matches), the calibrated path
# (any cameras, OpenCV lenses), the output checks and commit (aliasing
# paths, with oracles), each for FUZZ_SECONDS
# from its seed corpus; the coverage reached is printed.
FUZZ_SECONDS ?= 20
FUZZ_CC ?= clang-14
FUZZ_LIB_SRC = $(wildcard src/lib/*.c) src/io/er_io.c src/io/er_png.c src/io/er_outputs.c src/io/er_rectfile.c \
               src/cli/er_cli.c
FUZZERS = fuzz_png fuzz_text fuzz_cli fuzz_warp fuzz_rect fuzz_calib fuzz_outputs
HAVE_FUZZ_DEPS := $(shell test -f /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a && command -v $(FUZZ_CC) >/dev/null && echo yes)
fuzz-deps:
ifneq ($(HAVE_FUZZ_DEPS),yes)
	sh scripts/install_deps.sh --fuzz
endif

# (ASan's quarantine of freed memory at 64 MB: the harnesses free large
# images at every run, and the fuzzer's RSS limit counts the quarantine)
fuzz: $(FUZZERS:%=build/fuzz/%)
	@for f in $(FUZZERS); do \
	    mkdir -p build/fuzz/corpus_$$f; \
	    echo "fuzz: $$f for $(FUZZ_SECONDS) s"; \
	    if ! ASAN_OPTIONS=quarantine_size_mb=64 build/fuzz/$$f -max_total_time=$(FUZZ_SECONDS) \
	        -timeout=10 -rss_limit_mb=2048 \
	        -print_final_stats=1 -artifact_prefix=build/fuzz/$$f- \
	        build/fuzz/corpus_$$f tests/fuzz/corpus_$$f > build/fuzz/$$f.log 2>&1; then \
	        tail -40 build/fuzz/$$f.log; echo "fuzz: $$f FAILED"; exit 1; fi; \
	    grep -E "stat::(number_of_executed_units|new_units_added)" build/fuzz/$$f.log; \
	    echo "fuzz: $$f coverage: $$(grep -Eo 'cov: [0-9]+ ft: [0-9]+' build/fuzz/$$f.log | \
	        tail -1 | sed 's/cov: \([0-9]*\) ft: \([0-9]*\)/\1 edges, \2 features/')"; \
	done

# libpng from its source with the fuzzer's coverage (tests/fuzz/build_libpng.sh:
# Debian 12's 1.6.39 from the Debian archive, checked by SHA-256); without it
# (no network), the system's libpng, uninstrumented
FUZZ_PNG_URL = http://deb.debian.org/debian/pool/main/libp/libpng1.6/libpng1.6_1.6.39.orig.tar.gz
FUZZ_PNG_SHA256 = a00e9d2f2f664186e4202db9299397f851aea71b36a35e74910b8820e380d441
FUZZ_PNG = build/fuzz/libpng
$(FUZZ_PNG)/stamp: tests/fuzz/build_libpng.sh | fuzz-deps
	sh tests/fuzz/build_libpng.sh $(FUZZ_PNG) $(FUZZ_PNG_URL) $(FUZZ_PNG_SHA256) $(FUZZ_CC)
	touch $@

build/fuzz/%: tests/fuzz/%.c tests/fuzz/fuzz_common.h $(FUZZ_LIB_SRC) src/*/*.h $(FUZZ_PNG)/stamp \
              | fuzz-deps
	@mkdir -p build/fuzz
	if [ -f $(FUZZ_PNG)/libpng.a ]; then png_i="-I$(FUZZ_PNG)/src"; png_l="$(FUZZ_PNG)/libpng.a -lm"; \
	else png_i="$(PNG_CFLAGS)"; png_l="$(PNG_LIBS)"; fi; \
	$(FUZZ_CC) -g -O1 -fsanitize=fuzzer,address,undefined $$png_i $(INC_ALL) $< \
	    $(FUZZ_LIB_SRC) $$png_l -lz -pthread -o $@

clean:
	rm -rf build bin

# the header dependencies of every object and test (-MMD -MP)
-include $(wildcard $(B)/*/*.d $(B)/*.d)
