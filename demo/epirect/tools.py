# SPDX-License-Identifier: BSD-2-Clause (see LICENSE)
"""epirect.tools - the executables of one bin/ folder, called from Python.

One tested way of calling the binaries, shared by the demo and the figure
scripts: each function builds the command line, runs the executable, parses
its key=value output, and raises ToolError carrying the executable's own
error line when it fails.  Standard library only.

    import epirect
    t = epirect.Tools()                      # binaries of ../bin, or Tools("path/bin")
    k = t.sift_match("a.png", "b.png", "m.txt", ratio=0.8)
    print(k["matches"])                      # values are strings ...
    k = t.orsa_fundamental("a.png", "b.png", "m.txt", "F.txt", "inl.txt")
    print(epirect.floats(k["epipole0"]))     # ... helpers convert them
    t.rectify("loop_zhang", "a.png", "b.png", "F.txt", "inl.txt", "H0.txt", "H1.txt")
    F = epirect.read_matrix("F.txt")         # list of rows
"""
import os
import signal
import subprocess
import threading

from .formats import parse_kv

PACKAGE_PARENT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
ROOT = os.path.dirname(PACKAGE_PARENT)


def default_bin_dir():
    """$ER_BIN when set (the test suite on another build); the package's own
    bin/ when pip installed it (pyproject.toml: the executables inside the
    package); the folder the package sits in when it holds the executables
    (IPOL's flat bin/ folder, the Docker image); else bin/ of the repository."""
    if os.environ.get("ER_BIN"):
        return os.environ["ER_BIN"]
    here = os.path.dirname(os.path.abspath(__file__))
    if os.path.exists(os.path.join(here, "bin", "sift_match")) and not os.path.exists(
            os.path.join(ROOT, "bin", "sift_match")):
        return os.path.join(here, "bin")
    if os.path.exists(os.path.join(PACKAGE_PARENT, "sift_match")):
        return PACKAGE_PARENT
    return os.path.join(ROOT, "bin")

METHODS = ("hartley", "loop_zhang", "gluckman", "quasi_euclidean")


def shared_data(*parts):
    """A path under the test data folder: $ER_SHARED_DATA when set, else
    ../shared/data beside the repository (it may be absent)."""
    root = os.environ.get("ER_SHARED_DATA") or os.path.join(os.path.dirname(ROOT), "shared",
                                                            "data")
    return os.path.join(root, *parts)


class Completed:
    """What spawn returns: returncode, stdout, stderr (text), cpu (user +
    system seconds of the process and its children), peak_mb (its largest
    resident size), wall (seconds)."""

    def __init__(self, args, returncode, stdout, stderr, cpu, peak_mb, wall):
        self.args, self.returncode, self.stdout, self.stderr = args, returncode, stdout, stderr
        self.cpu, self.peak_mb, self.wall = cpu, peak_mb, wall

    def kv(self):
        return parse_kv(self.stdout)


def spawn(argv, timeout=None, started=None, cwd=None, env=None, preexec_fn=None, stdout=None):
    """The one way this project runs a program: argv (strings or numbers),
    its output read through unnamed temporary files (no pipe to fill),
    waited for by os.wait4 (its CPU time and peak memory, those of the
    descendants it waited for included, exact even when threads run several
    at once), killed after timeout seconds (returncode -9).  started(popen)
    is called once it runs (a registry of the processes to stop on a
    signal); cwd, env and preexec_fn (resource limits, a umask) as
    subprocess's; stdout, a file to write the standard output to instead of
    reading it (then stdout is "")."""
    import tempfile
    import time
    argv = [str(a) for a in argv]
    t = time.time()
    with tempfile.TemporaryFile() as fo, tempfile.TemporaryFile() as fe:
        p = subprocess.Popen(argv, stdout=stdout or fo, stderr=fe, cwd=cwd, env=env,
                             preexec_fn=preexec_fn)
        timer = None
        if timeout:
            timer = threading.Timer(timeout, p.kill)
            timer.start()
        try:
            if started:
                started(p)
            _, status, ru = os.wait4(p.pid, 0)
        finally:
            if timer:
                timer.cancel()
        p.returncode = os.waitstatus_to_exitcode(status)
        fo.seek(0)
        fe.seek(0)
        out = fo.read().decode("utf-8", "replace")
        err = fe.read().decode("utf-8", "replace")
    return Completed(argv, p.returncode, out, err, ru.ru_utime + ru.ru_stime,
                     ru.ru_maxrss / 1024.0, time.time() - t)


def start(argv, env=None):
    """A program started and not waited for, for a caller that signals it
    while it runs: its Popen (stdout and stderr pipes, text)."""
    return subprocess.Popen([str(a) for a in argv], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, env=env, text=True)


class ToolError(RuntimeError):
    """An executable failed: .program, .returncode, .message (its own line)."""

    def __init__(self, program, returncode, message):
        RuntimeError.__init__(self, message)
        self.program = program
        self.returncode = returncode
        self.message = message


class Tools:
    """The executables of one bin/ folder.  Command lines are built from each
    executable's own declaration of its options (`program --help-options`,
    read once): an option the executable does not declare is refused here,
    so that the wrapper and the binaries cannot disagree."""

    def __init__(self, bin_dir=None):
        self.bin_dir = bin_dir or default_bin_dir()
        self._decl = {}
        self._running = set()     # the processes under way (threads may run several)
        self._lock = threading.RLock()  # re-entrant: stop() runs in a signal handler
        self._stopped = None      # the signal that stopped this set of tools

    def stop(self, signum):
        """End every process under way (SIGTERM) and refuse to start others:
        for a signal handler, so that no child outlives the caller."""
        with self._lock:
            self._stopped = signum
            procs = list(self._running)
        for p in procs:
            try:
                p.terminate()
            except OSError:
                pass

    def _exe(self, program):
        exe = os.path.join(self.bin_dir, program)
        if not os.path.exists(exe):
            raise ToolError(program, -1, "%s: not built (run make)" % exe)
        return exe

    def options(self, program):
        """{name: (type, values, default)} as the executable declares them;
        ToolError when it cannot say (it crashed, or could not start: a
        missing library, exit 127), with the status the caller judges by."""
        if program not in self._decl:
            p = spawn([self._exe(program), "--help-options"])
            if p.returncode != 0:
                raise self._failure(program, p)
            table = {}
            for line in p.stdout.splitlines():
                f = line.split("\t")
                if line.startswith("#") or len(f) < 5 or f[0] == "positional":
                    continue
                table[f[0]] = (f[1], f[2], f[3])
            self._decl[program] = table
        return self._decl[program]

    def run(self, program, *args):
        """Run bin/program with args; returns its key=value output."""
        exe = self._exe(program)

        def started(p):
            with self._lock:
                self._running.add(p)
                stopped = self._stopped
            if stopped is not None:
                p.terminate()

        with self._lock:
            if self._stopped is not None:
                raise ToolError(program, -self._stopped, "%s: not started, the run was "
                                "stopped by a signal" % program)
        try:  # (ER_DIE_WITH_PARENT: the program ends if this process is killed)
            p = spawn([exe] + list(args), started=started,
                      env=dict(os.environ, ER_DIE_WITH_PARENT="1"))
        finally:
            with self._lock:
                self._running = {q for q in self._running if q.returncode is None}
        if p.returncode != 0:
            raise self._failure(program, p)
        return p.kv()

    @staticmethod
    def _failure(program, p):
        """The ToolError of a failed run: its own error line, or the signal."""
        lines = p.stderr.strip().splitlines()
        if p.returncode < 0:
            try:
                sig = signal.Signals(-p.returncode).name
            except ValueError:
                sig = "signal %d" % -p.returncode
            return ToolError(program, p.returncode, "%s: killed by %s%s" % (
                program, sig, (" (" + lines[-1] + ")") if lines else ""))
        return ToolError(program, p.returncode, lines[0] if lines else
                         "%s failed with status %d" % (program, p.returncode))

    def call(self, program, *files, **options):
        """Run program with options (keyword names with '_' for '-'; None or
        False: not given; True: a flag; a list or tuple: several values) and
        the positional files; "--" separates them."""
        decl = self.options(program)
        args = []
        for key, value in options.items():
            name = key.replace("_", "-")
            if name not in decl:
                raise ValueError("%s has no option --%s (it declares: %s)" % (
                    program, name, ", ".join(sorted(decl))))
            if value is None or value is False:
                continue
            kind = decl[name][0]
            if kind == "flag":
                if value is not True:
                    raise ValueError("--%s of %s is a flag" % (name, program))
                args.append("--" + name)
            else:
                vals = list(value) if isinstance(value, (list, tuple)) else [value]
                want = 2 if kind == "int2" else 1
                if len(vals) != want or any(str(v).startswith("--") for v in vals):
                    # a list must not carry other options in: ["0.8", "--max-pixels", "9"]
                    raise ValueError("--%s of %s takes %d value%s, not %r" % (
                        name, program, want, "s" if want > 1 else "", value))
                args.append("--" + name)
                args.extend(vals)
        return self.run(program, *(args + ["--"] + [f for f in files if f is not None]))

    def sift_match(self, im0, im1, matches, **options):
        return self.call("sift_match", im0, im1, matches, **options)

    def orsa_fundamental(self, im0, im1, matches, F, inliers, **options):
        return self.call("orsa_fundamental", im0, im1, matches, F, inliers, **options)

    def rectify(self, method, im0, im1, F, inliers, H0, H1, **options):
        """method: one of METHODS."""
        if method not in METHODS:
            raise ValueError("unknown method %r (one of %s)" % (method, ", ".join(METHODS)))
        return self.call("rectify_" + method, im0, im1, F, inliers, H0, H1, **options)

    def rectify_pair(self, im0, im1, rect=None, out0=None, out1=None, **options):
        """The chain in one process; with method="none", the matches and F
        alone (no positional output)."""
        return self.call("rectify_pair", im0, im1, rect, out0, out1, **options)

    def rectify_polar(self, im0, im1, F, inliers, out0, out1, map0=None, map1=None, **options):
        return self.call("rectify_polar", im0, im1, F, inliers, out0, out1, map0, map1,
                         **options)

    def rectify_calibrated(self, im0, im1, P0, P1, H0, H1, Pn0=None, Pn1=None, **options):
        return self.call("rectify_calibrated", im0, im1, P0, P1, H0, H1, Pn0, Pn1, **options)

    def rectify_metrics(self, im0, im1, H0, H1, inliers, **options):
        return self.call("rectify_metrics", im0, im1, H0, H1, inliers, **options)

    def warp_epipolar(self, im, H, out, **options):
        return self.call("warp_epipolar", im, H, out, **options)

    def disparity(self, rect0, rect1, H0, H1, inliers, out, **options):
        return self.call("disparity", rect0, rect1, H0, H1, inliers, out, **options)

    def compose_pair(self, left, right, out, **options):
        return self.call("compose_pair", left, right, out, **options)

    def fit_fundamental(self, matches, F, normalization=True):
        return self.call("fit_fundamental", matches, F, no_normalization=not normalization)

    def to_png(self, src, out, **options):
        return self.call("to_png", src, out, **options)

    def as_png(self, src, dst):
        """src at dst as a PNG: copied when it is one, else converted by to_png."""
        if src.endswith(".png"):
            import shutil
            shutil.copyfile(src, dst)
        else:
            self.to_png(src, dst)
        return dst
