#!/usr/bin/env python3
"""Runs that survive: checkpoints, --resume after SIGKILL/SIGINT, damaged checkpoints, full disks,
determinism across thread counts. Every comparison is byte for byte against an uninterrupted run
unless stated. Usage: test_restart.py PATH_TO_SPHFSI"""
import glob
import json
import os
import random
import re
import resource
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

SPHFSI = None
QUIET = ["--no-plot", "--quiet"]

# Short runs of a fluid, a solid and an FSI case, each a few seconds on one thread, with a
# checkpoint every few output times.
CASES = {
    "gate-flow": ["--set", "dx=0.008", "--set", "t_end=0.3", "--set", "frame_interval=0.05",
                  "--set", "checkpoint_interval=0.01"],
    "oscillating-plate": ["--set", "dx=0.004", "--set", "t_end=0.1", "--set", "frame_interval=0.02",
                          "--set", "checkpoint_interval=0.005"],
    "elastic-gate": ["--set", "dx=0.0025", "--set", "dx_solid=0.00125", "--set", "t_end=0.006",
                     "--set", "probe_interval=0.0005", "--set", "frame_interval=0.002",
                     "--set", "checkpoint_interval=0.0005"],
}


def sphfsi(*args, timeout=600):
    return subprocess.run([SPHFSI, *args], capture_output=True, text=True, timeout=timeout)


def start(*args):
    return subprocess.Popen([SPHFSI, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)


def read(path):
    with open(path, "rb") as f:
        return f.read()


def record(run_dir):
    with open(os.path.join(run_dir, "run.json")) as f:
        return json.load(f)


class RunFolders(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sphfsi-restart-")

    def tearDown(self):
        shutil.rmtree(self.tmp, ignore_errors=True)

    def path(self, name):
        return os.path.join(self.tmp, name)

    def checkpoints(self, out):
        return sorted(glob.glob(os.path.join(out, "checkpoints", "checkpoint_*.h5")))

    def assert_same_run(self, reference, resumed):
        """probes.csv, every frame file and the results byte for byte / exactly equal."""
        self.assertEqual(read(os.path.join(reference, "probes.csv")), read(os.path.join(resumed, "probes.csv")))
        frames = sorted(os.listdir(os.path.join(reference, "frames")))
        self.assertGreater(len(frames), 1)
        self.assertEqual(frames, sorted(os.listdir(os.path.join(resumed, "frames"))))
        for name in frames:
            self.assertEqual(read(os.path.join(reference, "frames", name)), read(os.path.join(resumed, "frames", name)), name)
        a, b = record(reference), record(resumed)
        self.assertEqual(b["status"], "completed")
        self.assertEqual(a["results"], b["results"])
        self.assertEqual(a["steps"], b["steps"])
        self.assertEqual(a["frames"], b["frames"])


class KillAndResume(RunFolders):
    def test_sigkill_at_random_moments_then_resume_is_bit_identical(self):
        rng = random.Random(20261213)
        for case, sets in CASES.items():
            with self.subTest(case=case):
                reference = self.path(case + "-reference")
                began = time.time()
                r = sphfsi("run", case, *sets, *QUIET, "--threads", "1", "--out", reference)
                self.assertEqual(r.returncode, 0, r.stderr)
                duration = time.time() - began
                out = self.path(case + "-killed")
                kills = 0
                proc = start("run", case, *sets, *QUIET, "--threads", "1", "--out", out)
                for _ in range(3):  # killed three times at random moments, resumed each time
                    time.sleep(rng.uniform(0.15, 0.45) * duration)
                    if proc.poll() is None:
                        proc.kill()
                        kills += 1
                    proc.wait()
                    proc.stderr.close()
                    proc = start("run", "--resume", out, *QUIET, "--threads", rng.choice(["1", "2"]))
                _, err = proc.communicate(timeout=600)
                self.assertEqual(proc.returncode, 0, err)
                self.assertGreaterEqual(kills, 2)
                self.assert_same_run(reference, out)
                self.assertGreaterEqual(len(record(out)["resumed_at_s"]), 1)

    def test_sigint_then_resume_is_bit_identical_and_a_second_sigint_exits_at_once(self):
        case, sets = "elastic-gate", CASES["elastic-gate"]
        reference = self.path("reference")
        r = sphfsi("run", case, *sets, *QUIET, "--threads", "1", "--out", reference)
        self.assertEqual(r.returncode, 0, r.stderr)
        out = self.path("interrupted")
        proc = start("run", case, *sets, *QUIET, "--threads", "1", "--out", out)
        while len(glob.glob(os.path.join(out, "checkpoints", "*.h5"))) < 2 and proc.poll() is None:
            time.sleep(0.02)
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=60)
        self.assertEqual(proc.returncode, 130, err)
        self.assertIn("--resume", err)
        self.assertEqual(record(out)["status"], "interrupted")
        # Resume, then two SIGINTs in a row: the second ends the process at once. They go once
        # the resumed run has written a checkpoint of its own (a fixed second's wait raced a fast
        # host, where the rest of the run took less).
        newest = self.checkpoints(out)[-1]
        proc = start("run", "--resume", out, *QUIET, "--threads", "1")
        while proc.poll() is None and self.checkpoints(out)[-1] <= newest:
            time.sleep(0.01)
        self.assertIsNone(proc.poll(), "the resumed run ended before it could be interrupted")
        proc.send_signal(signal.SIGINT)
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=60)
        self.assertIn(proc.returncode, (130, -signal.SIGINT))
        r = sphfsi("run", "--resume", out, *QUIET, "--threads", "2")
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assert_same_run(reference, out)

    def whole_and_resumed(self, case, integrator, sets, t_end, t_half):
        """The run to t_end, and the same run stopped at t_half and resumed with t_end: their folders."""
        args = ["--integrator", *integrator.split()] + sets
        tag = case + "-" + re.sub(r"[^A-Za-z0-9.=]+", "-", integrator)
        reference, out = self.path(tag + "-reference"), self.path(tag + "-resumed")
        self.assertEqual(sphfsi("run", case, *args, "--set", f"t_end={t_end}", "--out", reference).returncode, 0)
        self.assertEqual(sphfsi("run", case, *args, "--set", f"t_end={t_half}", "--out", out).returncode, 0)
        r = sphfsi("run", "--resume", out, "--set", f"t_end={t_end}", *QUIET)
        self.assertEqual(r.returncode, 0, r.stderr)
        return reference, out

    def test_fixed_step_erk_resumes_bit_identical_and_adaptive_within_tolerance(self):
        sets = ["--set", "dx=0.01", "--set", "frame_interval=0.05", "--set", "checkpoint_interval=0.05", *QUIET,
                "--threads", "1"]
        for integrator, exact in [("erk:ARKODE_BOGACKI_SHAMPINE_4_2_3 --set dt=2e-5", True),
                                  ("erk:ARKODE_DORMAND_PRINCE_7_4_5", False)]:
            with self.subTest(integrator=integrator):
                reference, out = self.whole_and_resumed("dam-break", integrator, sets, 0.3, 0.15)
                if exact:
                    self.assertEqual(read(os.path.join(reference, "probes.csv")), read(os.path.join(out, "probes.csv")))
                else:
                    # Adaptive: the error controller's history is not in ARKode's API, so the
                    # resumed steps differ; the front position must agree within rtol-sized error.
                    a, b = record(reference)["results"], record(out)["results"]
                    self.assertAlmostEqual(a["front_Z_final"], b["front_Z_final"], delta=1e-3 * a["front_Z_final"])
                    self.assertNotEqual(record(out)["steps"], 0)

    def test_multi_rate_runs_of_the_gate_resume_bit_identical(self):
        # The default (the multi-rate pc, the barrier implicit), and the explicit schemes at the
        # barrier's stable rule, whose dt_b the resumed part must derive as the first part did.
        sets = ["--set", "dx=0.0025", "--set", "dx_solid=0.00125", "--set", "frame_interval=0.001",
                "--set", "checkpoint_interval=0.002", *QUIET, "--threads", "1"]
        for integrator in ["pc",
                           "mri:ARKODE_MRI_GARK_ERK33a --set dt=1.5e-5 --set substep_cfl=0.9 --set barrier_dt=stable",
                           "erk:ARKODE_BOGACKI_SHAMPINE_4_2_3 --set dt=5e-6 --set barrier_dt=stable"]:
            with self.subTest(integrator=integrator):
                reference, out = self.whole_and_resumed("elastic-gate", integrator, sets, 0.004, 0.002)
                self.assertEqual(read(os.path.join(reference, "probes.csv")), read(os.path.join(out, "probes.csv")))


    def test_the_sph_schemes_resume_bit_identical(self):
        # kdk's reused rate, verlet's earlier level and dual's held configuration are kept in the
        # checkpoint beside y; the gate has the implicit barrier and the solid's Eq. 28 stress
        # update, the plate the artificial stress. A scheme that saved y alone would resume a
        # different run. dual needs fluid, and the multi-rate dual (its slow and fast rates kept at
        # one point) a solid beside it: the gate only.
        for case, sets, t_end, t_half in [
                ("elastic-gate", ["--set", "dx=0.0025", "--set", "dx_solid=0.00125", "--set", "frame_interval=0.001",
                                  "--set", "checkpoint_interval=0.002"], 0.004, 0.002),
                ("oscillating-plate", ["--set", "dx=0.004", "--set", "frame_interval=0.01",
                                       "--set", "checkpoint_interval=0.01"], 0.04, 0.02)]:
            # kdk (densities and stresses kicked with the velocities) is stable on these at small steps only.
            for integrator in ["kdk --set dt=auto --set cfl=0.05", "kdk2", "symplectic", "verlet --set verlet_steps=7",
                               "dual --set dt=auto --set cfl=1",
                               "dual --set dt=auto --set cfl=1 --set substeps=3"][:6 if case == "elastic-gate" else 4]:
                with self.subTest(case=case, integrator=integrator):
                    reference, out = self.whole_and_resumed(case, integrator, sets + [*QUIET, "--threads", "1"], t_end, t_half)
                    self.assertEqual(read(os.path.join(reference, "probes.csv")), read(os.path.join(out, "probes.csv")))


class SweepInterrupt(RunFolders):
    def test_an_interrupted_sweep_resumes_its_members(self):
        case, sets = "elastic-gate", CASES["elastic-gate"]
        reference = self.path("reference")
        r = sphfsi("run", case, *sets, "--set", "alpha=0.2", *QUIET, "--threads", "1", "--out", reference)
        self.assertEqual(r.returncode, 0, r.stderr)
        out = self.path("sweep")
        args = ["sweep", case, "--grid", "alpha=0.1,0.2", *sets, "--out", out, "--jobs", "2", "--threads", "1", "--no-plot"]
        proc = start(*args)
        members = [os.path.join(out, m) for m in ("alpha=0.1", "alpha=0.2")]
        while proc.poll() is None and any(len(glob.glob(os.path.join(m, "checkpoints", "*.h5"))) < 2 for m in members):
            time.sleep(0.02)
        proc.send_signal(signal.SIGINT)  # as Ctrl-C: the sweep passes it on to its members
        _, err = proc.communicate(timeout=120)
        self.assertEqual(proc.returncode, 130, err)
        self.assertIn("interrupted", err)
        for m in members:
            self.assertEqual(record(m)["status"], "interrupted")
        proc = start(*args)
        _, err = proc.communicate(timeout=600)
        self.assertEqual(proc.returncode, 0, err)
        with open(os.path.join(out, "summary.csv")) as f:
            rows = list(f)[1:]
        self.assertEqual(len(rows), 2)
        self.assertTrue(all(",completed," in row for row in rows), rows)
        for m in members:
            self.assertGreaterEqual(len(record(m)["resumed_at_s"]), 1)
        self.assert_same_run(reference, members[1])


class CheckpointFiles(RunFolders):
    ARGS = ["--set", "dx=0.01", "--set", "t_end=0.2", "--set", "frame_interval=0.02",
            "--set", "checkpoint_interval=0.05", "--set", "checkpoint_keep=3", *QUIET, "--threads", "1"]

    def completed_run(self, name):
        out = self.path(name)
        r = sphfsi("run", "dam-break", *self.ARGS, "--out", out)
        self.assertEqual(r.returncode, 0, r.stderr)
        return out

    def test_keeps_the_newest_and_resuming_a_completed_run_does_nothing(self):
        out = self.completed_run("done")
        self.assertEqual(len(self.checkpoints(out)), 3)
        before = read(os.path.join(out, "probes.csv"))
        r = sphfsi("run", "--resume", out, *QUIET)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertIn("nothing to resume", r.stderr)
        self.assertEqual(before, read(os.path.join(out, "probes.csv")))

    def test_damaged_newest_checkpoint_falls_back_to_the_previous_one(self):
        reference = self.completed_run("reference")
        import h5py
        for damage in ["truncate", "flip"]:
            with self.subTest(damage=damage):
                out = self.completed_run(damage)
                newest = self.checkpoints(out)[-1]
                if damage == "truncate":
                    os.truncate(newest, os.path.getsize(newest) // 2)
                else:  # one flipped bit inside the state vector's data
                    with h5py.File(newest, "r") as f:
                        offset = f["state"].id.get_chunk_info(0).byte_offset
                    with open(newest, "r+b") as f:
                        f.seek(offset + 100)
                        byte = f.read(1)[0]
                        f.seek(offset + 100)
                        f.write(bytes([byte ^ 0x10]))
                # The run looks unfinished to --resume, which must take the checkpoint before.
                rec = record(out)
                rec["status"] = "running"
                with open(os.path.join(out, "run.json"), "w") as f:
                    json.dump(rec, f)
                r = sphfsi("run", "--resume", out, *QUIET)
                self.assertEqual(r.returncode, 0, r.stderr)
                self.assertIn("warning: checkpoint", r.stderr)
                self.assertIn("damaged", r.stderr)
                self.assertEqual(record(out)["resumed_at_s"], [0.15])
                self.assert_same_run(reference, out)

    def test_resume_refuses_changed_parameters_but_takes_a_later_t_end(self):
        out = self.completed_run("run")
        r = sphfsi("run", "--resume", out, "--set", "alpha=0.5", *QUIET)
        self.assertEqual(r.returncode, 2)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn("alpha", r.stderr)
        self.assertIn("differs from the run being resumed", r.stderr)
        r = sphfsi("run", "--resume", out, "--set", "t_end=0.25", *QUIET)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.assertEqual(record(out)["simulated_time_s"], 0.25)
        with open(os.path.join(out, "probes.csv")) as f:
            times = [float(line.split(",")[0]) for line in list(f)[1:]]
        self.assertEqual(times, sorted(set(times)))  # no duplicate and no missing row
        self.assertAlmostEqual(times[-1], 0.25)

    def test_resume_without_checkpoint_or_folder_is_an_input_error(self):
        for target in [self.path("missing"), self.tmp]:
            r = sphfsi("run", "--resume", target, *QUIET)
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)


class HostileDisk(RunFolders):
    def test_a_write_that_fails_mid_run_stops_it_with_earlier_files_intact(self):
        # Files may not grow beyond 64 KiB (RLIMIT_FSIZE, SIGXFSZ ignored: the write fails with
        # EFBIG as on a full disk); frames.xdmf grows by a frame at a time and hits it first.
        def limit():
            signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
            resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 1024, 64 * 1024))
        out = self.path("full")
        r = subprocess.run([SPHFSI, "run", "dam-break", "--set", "dx=0.02", "--set", "t_end=2", "--set",
                            "frame_interval=0.01", *QUIET, "--threads", "1", "--out", out],
                           capture_output=True, text=True, timeout=300, preexec_fn=limit)
        self.assertEqual(r.returncode, 1, r.stderr)
        self.assertEqual(len(r.stderr.strip().splitlines()), 1, r.stderr)
        self.assertIn("frames.xdmf", r.stderr)
        rec = record(out)
        self.assertTrue(rec["status"].startswith("failed"), rec["status"])
        import h5py
        with h5py.File(os.path.join(out, "frames.h5"), "r") as f:
            self.assertGreater(len(f["frames"]), 5)
            for name in f["frames"]:
                self.assertEqual(f["frames"][name]["position"].shape[1], 3)
        r = sphfsi("run", "--resume", out, *QUIET)  # and it can go on from its last checkpoint
        self.assertEqual(r.returncode, 0, r.stderr)

    def test_an_output_folder_that_cannot_be_created(self):
        r = sphfsi("run", "dam-break", "--out", "/proc/sphfsi-cannot-be-here", *QUIET)
        self.assertEqual(r.returncode, 2)
        self.assertIn("cannot create output folder", r.stderr)


class Determinism(RunFolders):
    def test_one_and_two_threads_give_identical_files(self):
        for case, sets in CASES.items():
            with self.subTest(case=case):
                one, two = self.path(case + "-1"), self.path(case + "-2")
                for out, threads in [(one, "1"), (two, "2")]:
                    r = sphfsi("run", case, *sets, *QUIET, "--threads", threads, "--out", out)
                    self.assertEqual(r.returncode, 0, r.stderr)
                self.assert_same_run(one, two)

    def test_the_sph_schemes_do_not_depend_on_the_thread_count(self):
        # Their own loops over positions, densities and the implicit stage, threaded or not.
        for integrator, steps in [("kdk", ["dt=auto", "cfl=0.1"]), ("kdk2", []), ("symplectic", []), ("verlet", []),
                                  ("dual", ["dt=auto", "cfl=1"]), ("dual", ["dt=auto", "cfl=1", "substeps=3"])]:
            with self.subTest(integrator=integrator, steps=steps):
                sets = ["--set", f"integrator={integrator}", *CASES["elastic-gate"]] + [a for s in steps for a in ("--set", s)]
                name = integrator + "-".join([""] + steps[2:])
                one, two = self.path(name + "-1"), self.path(name + "-2")
                for out, threads in [(one, "1"), (two, "2")]:
                    r = sphfsi("run", "elastic-gate", *sets, *QUIET, "--threads", threads, "--out", out)
                    self.assertEqual(r.returncode, 0, r.stderr)
                self.assert_same_run(one, two)

    def test_adaptive_erk_steps_do_not_depend_on_the_thread_count(self):
        # Tight tolerances under a loose CFL cap, so ARKode's error norm sets the steps; the dam
        # break's 25 000 components are enough for its vector operations to run threaded.
        sets = ["--set", "integrator=erk:ARKODE_BOGACKI_SHAMPINE_4_2_3", "--set", "rtol=1e-9",
                "--set", "atol=1e-9", "--set", "cfl=4", "--set", "t_end=0.002", "--set", "frame_interval=0.001"]
        one, two = self.path("erk-1"), self.path("erk-2")
        for out, threads in [(one, "1"), (two, "2")]:
            r = sphfsi("run", "dam-break", *sets, *QUIET, "--threads", threads, "--out", out)
            self.assertEqual(r.returncode, 0, r.stderr)
        self.assertGreater(record(one)["integrator"]["statistics"]["accuracy_limited_steps"], 0)
        self.assert_same_run(one, two)


if __name__ == "__main__":
    SPHFSI = os.path.abspath(sys.argv.pop(1))
    unittest.main(verbosity=2)
