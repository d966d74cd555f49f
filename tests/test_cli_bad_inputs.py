"""Issue 15: every bad input is refused in one line (exit 2), and no wrong answer is printed with exit 0.

Three tables:

* ``CLI_CASES``: bad input through the command line, run in-process through
  ``npid_lib.cli.main.main`` (stdout and stderr captured): exit status 2, nothing on stdout,
  exactly one stderr line ``npid <command>: error: ...`` naming the flag or file and the problem.
* ``SUBPROCESS_CASES``: the cases that used to print numpy/scipy warnings or tracebacks, run as
  real processes (in parallel), so that what reaches the terminal is checked as a user sees it.
* ``LIBRARY_CASES``: bad calls to the library: a ``ValueError`` (or subclass) naming the parameter.

Plus the badly scaled plants that are valid: either a right (verified) answer or a refusal.
"""
from __future__ import annotations

import json
import subprocess
import sys
import warnings

import numpy as np
import pytest

from npid_lib.cli.main import main
from npid_lib.paper import srv02b
from npid_lib.servo.settings import RunSettings
from npid_lib.theory.design import NPIDDesign, NumericalDesignError, high_gain_coefficient, paper_design

#: A valid 2-state plant (the README's example); each case changes some of its keys.
BASE = {"A": [[-0.2, -4.0], [1.0, 0.0]], "B": [1.0, 0.0], "C": [0.0, 1.0], "K0": [1.0, 2.0], "K_high": [[0.0, 3.0]]}


def plant(**changes) -> str:
    spec = dict(BASE)
    spec.update(changes)
    return json.dumps(spec)


#: name -> file content (str or bytes) for the plant-file cases; "@path" means that path itself.
PLANTS = {
    "tiny entries 1e-320": plant(A=[[-2e-320, -4e-320], [1e-320, 0.0]], B=[1e-320, 0.0]),
    "P overflows": plant(Q_L=[[1e308, 0], [0, 1e308]]),
    "number as string": plant(A=[["-0.2", -4.0], [1.0, 0.0]]),
    "boolean in K0": plant(K0=[True, 2.0]),
    "booleans in B": plant(B=[True, False]),
    "B all zeros": plant(B=[0.0, 0.0]),
    "400-digit integer": plant().replace("-4.0", "-" + "9" * 400),
    "5000-digit integer": plant().replace("-4.0", "-" + "9" * 5000),
    "nested 200000 deep": "[" * 200_000 + "]" * 200_000,
    "non-UTF-8 byte": b'{"A": "\xff"}',
    "1e308 entries: A - B K0 overflows": plant(B=[1e308, 0.0], K0=[2.0, 2.0]),
    "1e308 entries: poles overflow": plant(A=[[1e308, 1e308], [1e308, 1e308]]),
    "1e308 entry: pole within rounding of 0": plant(A=[[-1e308, -4.0], [1.0, 0.0]]),
    "near-marginal pole": plant(A=[[-1e-13, 0.0], [1.0, -1.0]], B=[1.0, 1.0], K0=[0.0, 0.0], K_high=[[0.0, 1.0]]),
    "index as string": plant(velocity_index="0"),
    "index as float": plant(position_index=1.0),
    "index as boolean": plant(position_index=True),
    "duplicate key": '{"A": [[-1]], "A": [[-1]], "B": [1], "C": [1], "K0": [1], "K_high": [[1]]}',
    "Infinity": plant(K0=[float("inf"), 2.0]),
    "matrix of strings": plant(Q_L="identity"),
}

#: (id, argv with {plant}/{tmp} placeholders, substrings the one stderr line must hold).
CLI_CASES = [
    *[(f"design: {name}", ["design", "--plant", "{plant}", "--json"], ["--plant", what])
      for name, what in [
          ("tiny entries 1e-320", "P: the computed P does not solve"),
          ("P overflows", "P: overflows the floating-point range"),
          ("number as string", "A: expected numbers, got '-0.2' (a string)"),
          ("boolean in K0", "K0: expected numbers, got True (a boolean)"),
          ("booleans in B", "B: expected numbers, got True (a boolean)"),
          ("B all zeros", "B: expected a nonzero input column"),
          ("400-digit integer", "A: expected numbers within +-1.8e+308, got an integer of 400 digits"),
          ("5000-digit integer", "not a valid plant file"),
          ("nested 200000 deep", "nested 200000 levels deep; a plant file is at most 4"),
          ("non-UTF-8 byte", "not UTF-8 text (byte 0xff at offset 7)"),
          ("1e308 entries: A - B K0 overflows", "A - B K0: overflows the floating-point range"),
          ("1e308 entries: poles overflow", "A - B K0: its eigenvalues (the closed-loop poles) overflow"),
          ("1e308 entry: pole within rounding of 0", "within rounding error"),
          ("near-marginal pole", "P: the Lyapunov equation A_L' P + P A_L = -Q_L is too ill-conditioned"),
          ("index as string", "velocity_index: expected an integer state index in 0..1, got '0'"),
          ("index as float", "position_index: expected an integer state index in 0..1, got 1.0"),
          ("index as boolean", "position_index: expected an integer state index in 0..1, got True"),
          ("duplicate key", "the key 'A' is given twice"),
          ("Infinity", "K0: expected finite numbers"),
          ("matrix of strings", "Q_L: expected numbers, got 'identity'"),
      ]],
    ("design: --plant empty", ["design", "--plant", ""], ["--plant: expected a file name, got an empty string"]),
    ("design: --plant /dev/zero", ["design", "--plant", "/dev/zero"], ["--plant '/dev/zero'", "larger than 10 MB"]),
    ("design: --plant a folder", ["design", "--plant", "{tmp}"], ["--plant", "cannot read it: Is a directory"]),
    ("simulate: --amplitude 1e308 (NaN metrics)", ["simulate", "--amplitude", "1e308"],
     ["--amplitude", "metrics are not finite", "rms_error_rad = nan"]),
    ("simulate: --amplitude 1e200 --json (Infinity)", ["simulate", "--amplitude", "1e200", "--json"],
     ["--amplitude", "metrics are not finite", "rms_error_rad = inf"]),
    ("simulate: --ts 1e-320 (overflow)", ["simulate", "--ts", "1e-320"], ["--duration, --ts", "duration / ts = inf"]),
    ("simulate: --freq inf", ["simulate", "--freq", "inf"], ["--freq: expected a finite number"]),
    ("simulate: --seed true", ["simulate", "--seed", "true"], ["--seed", "invalid int value"]),
    ("simulate: --delay 1.5", ["simulate", "--delay", "1.5"], ["--delay", "invalid int value"]),
    ("reproduce: --out empty", ["reproduce", "--out", ""], ["--out: expected a folder name, got an empty string"]),
    ("reproduce: --out 300 characters", ["reproduce", "--out", "{tmp}/" + "x" * 300],
     ["--out: cannot create folder", "File name too long"]),
    ("no command", [], ["npid: error:"]),
    ("unknown command", ["bogus"], ["npid: error:", "invalid choice: 'bogus'"]),
]


def _argv(argv: list[str], tmp_path, case_id: str) -> list[str]:
    name = case_id.removeprefix("design: ")
    path = tmp_path / "plant.json"
    if name in PLANTS:
        content = PLANTS[name]
        (path.write_bytes if isinstance(content, bytes) else path.write_text)(content)
    return [a.replace("{plant}", str(path)).replace("{tmp}", str(tmp_path)) for a in argv]


def assert_one_line(rc: int, out: str, err: str, command: str | None, expected: list[str]) -> None:
    assert rc == 2, err
    assert out == ""
    lines = err.splitlines()
    assert len(lines) == 1, err
    assert lines[0].startswith(f"npid {command}: error: " if command else "npid: error: "), lines[0]
    for text in expected:
        assert text in lines[0], lines[0]
    assert "Traceback" not in err


@pytest.mark.parametrize("argv, expected", [c[1:] for c in CLI_CASES], ids=[c[0] for c in CLI_CASES])
def test_bad_input_is_one_line_on_stderr_with_exit_2(argv, expected, tmp_path, capsys, request):
    case_id = request.node.callspec.id
    argv = _argv(argv, tmp_path, case_id)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        rc = main(argv)
    out, err = capsys.readouterr()
    command = argv[0] if argv and argv[0] in ("design", "simulate", "reproduce") else None
    assert_one_line(rc, out, err, command, expected)
    assert not caught, [str(w.message) for w in caught]  # no warning escapes a command


#: The cases that printed warnings or tracebacks before, as real processes.
SUBPROCESS_CASES = ["design: tiny entries 1e-320", "design: 1e308 entries: A - B K0 overflows",
                    "design: nested 200000 deep", "design: 400-digit integer",
                    "simulate: --amplitude 1e200 --json (Infinity)", "simulate: --ts 1e-320 (overflow)"]


def test_what_reaches_the_terminal_is_one_line(tmp_path):
    cases = {c[0]: c for c in CLI_CASES}
    procs = []
    for i, case_id in enumerate(SUBPROCESS_CASES):
        folder = tmp_path / str(i)
        folder.mkdir()
        argv = _argv(cases[case_id][1], folder, case_id)
        procs.append((case_id, argv, subprocess.Popen([sys.executable, "-m", "npid_lib", *argv], text=True,
                                                      stdout=subprocess.PIPE, stderr=subprocess.PIPE)))
    for case_id, argv, proc in procs:
        out, err = proc.communicate(timeout=120)
        assert_one_line(proc.returncode, out, err, argv[0], cases[case_id][2])


# ----------------------------------------------------------------------------- valid but badly scaled

def test_huge_Q_L_gives_the_right_P_not_a_wrong_one(tmp_path, capsys):
    """Q_L = 1e300 I: P is 1e300 times the P of Q_L = I (it used to be 1e-303, a residual of 1)."""
    f = tmp_path / "plant.json"
    f.write_text(plant(Q_L=[[1e300, 0], [0, 1e300]]))
    assert main(["design", "--plant", str(f), "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    reference = NPIDDesign(BASE["A"], BASE["B"], BASE["C"], BASE["K0"], BASE["K_high"])
    np.testing.assert_allclose(np.array(out["P"]) / 1e300, reference.P, rtol=1e-12)
    A_L = np.array(BASE["A"]) - np.outer(BASE["B"], BASE["K0"])
    P = np.array(out["P"]) / 1e300
    assert np.linalg.norm(A_L.T @ P + P @ A_L + np.eye(2)) < 1e-8
    assert out["cpb"] == pytest.approx(1e300 * reference.cpb, rel=1e-12) and out["friction_compensation"] is True


def test_every_printed_design_is_verified():
    """The SRV-02B design's own check numbers, and the tolerances the README states."""
    from npid_lib.theory import design

    d = paper_design()
    assert design.LYAPUNOV_RESIDUAL_TOL == 1e-8 and design.P_ERROR_TOL == 1e-6
    residual = np.linalg.norm(d.A_L.T @ d.P + d.P @ d.A_L + d.Q_L) / np.linalg.norm(d.Q_L)
    assert residual < 1e-10
    assert d.P_relative_error < 1e-9
    assert 0 < d.cpb_tolerance < 1e-6 < d.cpb


def test_json_output_is_strict():
    from npid_lib.cli.output import nonfinite_paths, strict_json

    assert nonfinite_paths({"a": [1.0, float("nan")], "b": {"c": float("inf")}}) == ["a[1]", "b.c"]
    with pytest.raises(ValueError, match=r"^a\[1\]: the result is not a finite number"):
        strict_json({"a": [1.0, float("nan")]})
    assert json.loads(strict_json({"a": [1.0, 2]})) == {"a": [1.0, 2]}


# ----------------------------------------------------------------------------- the library

A, B, C = srv02b.state_matrices()
K0, K1 = srv02b.K0_PRINTED, srv02b.K1


def _design(**kw):
    args = dict(A=A, B=B, C=C, K0=K0, K_high=[K1])
    args.update(kw)
    return NPIDDesign(**args)


def _simulate(**kw):
    from npid_lib.servo.loop import simulate

    return simulate(duration=1.0, **kw)


def _reproduce(tmp, **kw):
    from npid_lib.reproduce import reproduce

    return reproduce(**{"out": tmp, **kw})


#: (id, call taking tmp_path, the message's start as a regex).
LIBRARY_CASES = [
    ("A None", lambda t: NPIDDesign(None, B, C, K0, [K1]), r"^A: expected numbers, got None$"),
    ("A string entry", lambda t: _design(A=[["-2.36", 0, 0], [1, 0, 0], [0, 1, 0]]), r"^A: expected numbers, got '-2.36' \(a string\)"),
    ("K0 boolean", lambda t: _design(K0=[True, 33.33, 100]), r"^K0: expected numbers, got True \(a boolean\)"),
    ("B boolean array", lambda t: _design(B=np.array([True, False, False])), r"^B: expected numbers, got an array of booleans"),
    ("B zeros", lambda t: _design(B=[0.0, 0.0, 0.0]), r"^B: expected a nonzero input column"),
    ("A integer overflow", lambda t: _design(A=[[-10**400, 0, 0], [1, 0, 0], [0, 1, 0]]), r"^A: expected numbers within \+-1.8e\+308"),
    ("A complex", lambda t: _design(A=np.eye(3) * 1j), r"^A: expected numbers, got an array of complex numbers"),
    ("A ragged", lambda t: _design(A=[[1, 2, 3], [1, 2]]), r"^A: expected a rectangular array of numbers"),
    ("K_high entry string", lambda t: _design(K_high=[["0", 33.33, 0]]), r"^K_high\[0\]: expected numbers"),
    ("velocity_index float", lambda t: _design(velocity_index=0.0), r"^velocity_index: expected an integer state index"),
    ("position_index bool", lambda t: _design(position_index=True), r"^position_index: expected an integer state index"),
    ("from_statespace None", lambda t: NPIDDesign.from_statespace(None, K0, [K1]), r"^sys: expected a python-control StateSpace"),
    ("sector_value scalar", lambda t: paper_design().sector_value(1.0), r"^x: expected states with last dimension 3"),
    ("sector_value string", lambda t: paper_design().sector_value([1.0, "2", 3.0]), r"^x: expected numbers"),
    ("switching_matrix bool", lambda t: paper_design().switching_matrix(True), r"^k: expected a high-gain term index"),
    ("switching_matrix out of range", lambda t: paper_design().switching_matrix(5), r"^k: expected a high-gain term index"),
    ("bibo_bound overflow", lambda t: paper_design().bibo_bound(10**400), r"^xi_bar: expected a number within"),
    ("bibo_bound string", lambda t: paper_design().bibo_bound("1"), r"^xi_bar: expected a number, got '1' \(a string\)"),
    ("gain boolean", lambda t: paper_design().gain([1.0, 0.0, 0.0], [True]), r"^k_coeffs: expected numbers"),
    ("high_gain_coefficient string", lambda t: high_gain_coefficient(0.1, "5", 0.006), r"^m1: expected a number, got '5'"),
    ("tiny plant", lambda t: NPIDDesign([[-2e-320, -4e-320], [1e-320, 0.0]], [1e-320, 0.0], [0, 1], [1, 2], [[0, 3]]),
     r"^P: "),
    ("P overflows", lambda t: _design(Q_L=np.eye(3) * 1e308), r"^P: overflows"),
    ("near-marginal", lambda t: NPIDDesign(np.diag([-1e-13, -1.0]), [1, 1], [1, 0], [0, 0], [[1, 0]]),
     r"^P: the Lyapunov equation .* is too ill-conditioned"),
    ("A - B K0 overflows", lambda t: _design(B=[1e308, 0, 0]), r"^A - B K0: overflows"),
    ("RunSettings noise string", lambda t: RunSettings(noise="False"), r"^noise: expected True or False, got 'False'"),
    ("RunSettings friction 1", lambda t: RunSettings(friction=1), r"^friction: expected True or False, got 1"),
    ("RunSettings seed bool", lambda t: RunSettings(seed=True), r"^seed: expected an integer >= 0"),
    ("RunSettings ts 1e-320", lambda t: RunSettings(ts=1e-320), r"^duration, ts: expected at most 2000000 samples"),
    ("RunSettings m1 string", lambda t: RunSettings.make(m1="2"), r"^m1: expected a number, got '2' \(a string\)"),
    ("RunSettings amplitude overflow", lambda t: RunSettings.make(amplitude=10**400), r"^amplitude: expected a number within"),
    ("RunSettings x0 boolean", lambda t: RunSettings(x0=(True, 0.0, 0.0)), r"^x0: expected numbers, got True"),
    ("simulate noise string", lambda t: _simulate(noise="False"), r"^noise: expected True or False, got 'False'"),
    ("reproduce out empty", lambda t: _reproduce(""), r"^--out: expected a folder name, got an empty string"),
    ("reproduce out None", lambda t: _reproduce(None), r"^--out: expected a folder name, got None"),
    ("reproduce progress string", lambda t: _reproduce(t, progress="no"), r"^progress: expected True or False, got 'no'"),
]


@pytest.mark.parametrize("call, pattern", [c[1:] for c in LIBRARY_CASES], ids=[c[0] for c in LIBRARY_CASES])
def test_bad_library_call_raises_value_error_naming_the_parameter(call, pattern, tmp_path):
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # a warning is not a refusal
        with pytest.raises(ValueError, match=pattern):
            call(tmp_path)


def test_numerical_refusals_are_a_value_error_subclass():
    assert issubclass(NumericalDesignError, ValueError)
    with pytest.raises(NumericalDesignError, match=r"rescale the plant"):
        _design(Q_L=np.eye(3) * 1e308)
    d = _design(C=[0.0, 1e-9, 0.0])  # a small C is not "all zeros"
    assert d.cpb > 0


@pytest.mark.parametrize("argv, flag", [
    (["robustness", "--sample", "200"], "--sample"),    # an abbreviation of --samples
    (["simulate", "--ampl", "0.2"], "--ampl"),          # an abbreviation of --amplitude
])
def test_abbreviated_flags_are_refused(argv, flag, capsys):
    """allow_abbrev=False on the parser and every sub-parser: a prefix of a flag is not that flag."""
    rc = main(argv)
    out, err = capsys.readouterr()
    assert_one_line(rc, out, err, argv[0], ["unrecognized arguments", flag])
