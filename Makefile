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
CFLAGS   = -std=c99 -Wall -Wextra -pedantic -O2 $(SAN_FLAGS)
CXXFLAGS = -std=c++17 -Wall -Wextra -O2 $(SAN_FLAGS)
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
LIB_OBJ = $(LIB_SRC:%.c=$(B)/%.o)
SHIM_OBJ = $(B)/er_opencv.o
CERES_OBJ = $(B)/er_ceres.o

TESTS = test_png test_io test_cli test_linalg test_reduce test_fundamental test_orsa test_rectify test_quasi_euclidean test_calibrated tool_warp

HAVE_DEPS := $(shell pkg-config --exists libpng 2>/dev/null && \
	test -f /usr/include/opencv4/opencv2/features2d.hpp && \
	test -f /usr/include/ceres/ceres.h && command -v $(CXX) >/dev/null && echo yes)

# what the full test suite and the figures need besides (chromium for the
# results page, matplotlib for the plots): installed by make test / figures
HAVE_TEST_DEPS := $(shell command -v chromium >/dev/null && \
	$(PYTHON) -c 'import matplotlib' 2>/dev/null && echo yes)

.PHONY: all deps test-deps fuzz-deps demo test figures clean sanitize fuzz $(PROGS)

all: $(PROGS:%=$(BINDIR)/%)

deps:
ifneq ($(HAVE_DEPS),yes)
	sh scripts/install_deps.sh
endif

test-deps:
ifneq ($(HAVE_TEST_DEPS),yes)
	sh scripts/install_deps.sh --test
endif

$(PROGS): %: $(BINDIR)/%

$(B)/%.o: src/%.c src/*.h | deps $(B)
	$(CC) $(CFLAGS) $(PNG_CFLAGS) -Isrc -c $< -o $@

$(B)/er_opencv.o: src/er_opencv.cpp src/er_sift.h src/er_decode.h src/er_error.h src/er_image.h | deps $(B)
	$(CXX) $(CXXFLAGS) -pthread $(CV_CFLAGS) -Isrc -c $< -o $@

# the same shim without image decoding: sift_match does not load imgcodecs
$(B)/er_opencv_sift.o: src/er_opencv.cpp src/er_sift.h src/er_error.h src/er_image.h | deps $(B)
	$(CXX) $(CXXFLAGS) -pthread -DER_OPENCV_SIFT_ONLY $(CV_CFLAGS) -Isrc -c $< -o $@

$(BINDIR)/sift_match: $(B)/sift_match.o $(B)/er_opencv_sift.o $(B)/liber.a | $(BINDIR)
	$(CXX) $(LDFLAGS) $^ $(PNG_LIBS) -lopencv_features2d -lopencv_core -pthread -o $@

$(B)/liber.a: $(LIB_OBJ)
	rm -f $@
	ar rcs $@ $^

$(C_PROGS:%=$(BINDIR)/%): $(BINDIR)/%: $(B)/%.o $(B)/liber.a | $(BINDIR)
	$(CC) $(CFLAGS) $^ $(PNG_LIBS) -pthread -o $@

$(B)/er_ceres.o: src/er_ceres.cpp src/*.h | deps $(B)
	$(CXX) $(CXXFLAGS) $(CERES_CFLAGS) -Isrc -c $< -o $@

$(CERES_PROGS:%=$(BINDIR)/%): $(BINDIR)/%: $(B)/%.o $(CERES_OBJ) $(B)/liber.a | $(BINDIR)
	$(CXX) $(LDFLAGS) $^ $(PNG_LIBS) $(CERES_LIBS) -o $@

$(CV_PROGS:%=$(BINDIR)/%): $(BINDIR)/%: $(B)/%.o $(SHIM_OBJ) $(B)/liber.a | $(BINDIR)
	$(CXX) $(LDFLAGS) $^ $(PNG_LIBS) $(CV_LIBS) -pthread -o $@

$(B)/test_%: tests/test_%.c tests/*.h $(CERES_OBJ) $(B)/liber.a | $(B)
	$(CC) $(CFLAGS) $(PNG_CFLAGS) -Isrc -Itests -c $< -o $@.o
	$(CXX) $(LDFLAGS) $@.o $(CERES_OBJ) $(B)/liber.a $(PNG_LIBS) $(CERES_LIBS) -lz -pthread -o $@

$(B)/tool_%: tests/tool_%.c $(B)/liber.a | $(B)
	$(CC) $(CFLAGS) $(PNG_CFLAGS) -Isrc $< $(B)/liber.a $(PNG_LIBS) -pthread -o $@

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
# readers and the option parser, each for FUZZ_SECONDS from its seed corpus.
FUZZ_SECONDS ?= 20
FUZZ_CC ?= clang-14
FUZZ_LIB_SRC = src/er_error.c src/er_image.c src/er_io.c src/er_png.c src/er_cli.c src/er_outputs.c
FUZZERS = fuzz_png fuzz_text fuzz_cli
HAVE_FUZZ_DEPS := $(shell test -f /usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a && command -v $(FUZZ_CC) >/dev/null && echo yes)
fuzz-deps:
ifneq ($(HAVE_FUZZ_DEPS),yes)
	sh scripts/install_deps.sh --fuzz
endif

fuzz: $(FUZZERS:%=build/fuzz/%)
	@for f in $(FUZZERS); do \
	    mkdir -p build/fuzz/corpus_$$f; \
	    echo "fuzz: $$f for $(FUZZ_SECONDS) s"; \
	    if ! build/fuzz/$$f -max_total_time=$(FUZZ_SECONDS) -timeout=10 -rss_limit_mb=2048 \
	        -print_final_stats=1 -artifact_prefix=build/fuzz/$$f- \
	        build/fuzz/corpus_$$f tests/fuzz/corpus_$$f > build/fuzz/$$f.log 2>&1; then \
	        tail -40 build/fuzz/$$f.log; echo "fuzz: $$f FAILED"; exit 1; fi; \
	    grep -E "stat::(number_of_executed_units|new_units_added)" build/fuzz/$$f.log; \
	done

build/fuzz/%: tests/fuzz/%.c tests/fuzz/fuzz_common.h $(FUZZ_LIB_SRC) src/*.h | fuzz-deps
	@mkdir -p build/fuzz
	$(FUZZ_CC) -g -O1 -fsanitize=fuzzer,address,undefined $(PNG_CFLAGS) -Isrc $< \
	    $(FUZZ_LIB_SRC) $(PNG_LIBS) -o $@

clean:
	rm -rf build bin
