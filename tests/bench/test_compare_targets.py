#!/usr/bin/env python3
"""bench/compare_targets.py on made-up compare.sh runs: the verdicts follow
the issue's thresholds (4x LAMMPS, 1.8x our 1 thread, 1 KiB per particle,
one digest) and the limits it names are computed from the runs' numbers."""
import json
import os
import subprocess
import sys
import tempfile
import unittest

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
SCRIPT = os.path.join(ROOT, "bench", "compare_targets.py")


def write_json(path, obj):
    with open(path, "w") as f:
        json.dump(obj, f)


def bench_out(d, name, threads, rate, phases_ms, digest="00f01a6e5dcbbcb4", bytes_pp=700.0):
    path = os.path.join(d, name + ".json")
    sps = {k: v * 1e-3 for k, v in phases_ms.items()}
    sps["total"] = sum(sps.values())
    write_json(path, {"particles": 1000, "dt": 1e-5, "steps": 100, "threads": threads, "particle_steps_per_second": rate,
                      "seconds_per_step": sps, "digest": digest, "engine_bytes_per_particle": bytes_pp,
                      "bed": {"digest": "45654de65aef2e05"}})
    return path


def run_entry(rate, log, rep=1, info=""):
    return {"repeat": rep, "particle_steps_per_second": rate, "particles": 1000, "info": info, "log": log}


class CompareTargets(unittest.TestCase):
    def check(self, sz1, sz2, pair, lmp1, lmp2, cpu0, cpu1, digests=("a", "a", "a", "a"), bytes_pp=700.0):
        tmp = tempfile.TemporaryDirectory()
        self.addCleanup(tmp.cleanup)
        d = tmp.name
        # 1 thread: 1.0 ms per step split 0.7 / 0.2 / 0.05 / 0.03 / 0.02.
        p1 = {"contacts": 0.7, "integration": 0.2, "walls": 0.05, "neighbour_search": 0.03, "other": 0.02}
        # 2 threads: the contacts halve exactly, the integration only to 0.15 ms (+0.05 above halving).
        p2 = {"contacts": 0.35, "integration": 0.15, "walls": 0.025, "neighbour_search": 0.015, "other": 0.01}
        j1 = bench_out(d, "t1", 1, sz1, p1, digests[0], bytes_pp)
        j2 = bench_out(d, "t2", 2, sz2, p2, digests[1], bytes_pp)
        c0 = bench_out(d, "c0", 1, cpu0, p1, digests[2], bytes_pp)
        c1 = bench_out(d, "c1", 1, cpu1, p1, digests[3], bytes_pp)
        runs = {"shearzone1": [run_entry(sz1, j1)], "shearzone2": [run_entry(sz2, j2)],
                "szpair2": [run_entry(pair, j1, info="a=%g,b=%g" % (pair / 2, pair / 2))],
                "szcpu0": [run_entry(cpu0, c0)], "szcpu1": [run_entry(cpu1, c1)],
                "lammps1": [run_entry(lmp1, "-")], "lammps2": [run_entry(lmp2, "-")]}
        best = {k: v[0]["particle_steps_per_second"] for k, v in runs.items()}
        cj = os.path.join(d, "compare.json")
        write_json(cj, {"workloads": ["hard"], "runs": {"hard": runs}, "best": {"hard": best}})
        vj = os.path.join(d, "targets.json")
        p = subprocess.run([sys.executable, SCRIPT, cj, "--json", vj], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(vj) as f:
            verdicts = {v["id"]: v["met"] for v in json.load(f)["targets"]}
        return p.stdout, verdicts

    def test_all_met(self):
        # 12 M on 1 thread = 4.0x a 3 M LAMMPS; 21.6 M on 2 = 1.8x and 4.0x a 5.4 M LAMMPS 2: each exactly at its limit.
        text, v = self.check(12e6, 21.6e6, 23e6, 3e6, 5.4e6, 12e6, 11e6)
        self.assertEqual(v, {"1t_vs_lammps1": True, "2t_vs_1t": True, "2t_vs_lammps2": True, "memory": True, "digest": True})
        self.assertNotIn("What limits", text)

    def test_scaling_short_names_the_ceiling_and_the_phase(self):
        # 1.5x our 1 thread (18 / 12 M), the paired runs 20 M = 1.67x: 90 % of the ceiling.
        text, v = self.check(12e6, 18e6, 20e6, 2e6, 4e6, 12e6, 11e6)
        self.assertFalse(v["2t_vs_1t"])
        self.assertIn("reached 1.67× one run alone", text)
        self.assertIn("reached 90 % of that", text)
        # (12 + 11) / 12 = 1.92 from the pinned runs.
        self.assertIn("bounds perfect scaling at 1.92×", text)
        # The integration is the phase above halving: 0.2 -> 0.15 ms, +0.05; contacts +0.000.
        self.assertIn("integration 0.200 → 0.150 (+0.050)", text)
        self.assertIn("contacts 0.700 → 0.350 (+0.000)", text)

    def test_one_thread_short_from_the_machine_or_the_code(self):
        # 11 M against 4 x 3 M = 12 M; a pinned run gave 12.5 M: the machine's phase.
        text, v = self.check(11e6, 20e6, 22e6, 3e6, 5e6, 12.5e6, 10e6)
        self.assertFalse(v["1t_vs_lammps1"])
        self.assertIn("the machine's phase", text)
        # Every 1-thread run below 12 M: the code, with the 1-thread phase split (contacts 70 % of 1.0 ms).
        text, v = self.check(11e6, 20e6, 22e6, 3e6, 5e6, 11.5e6, 10e6)
        self.assertIn("the code", text)
        self.assertIn("contacts 70 %", text)

    def test_memory_and_digest(self):
        text, v = self.check(12e6, 21.6e6, 23e6, 3e6, 5.4e6, 12e6, 11e6, digests=("a", "b", "a", "a"), bytes_pp=1100)
        self.assertFalse(v["memory"])
        self.assertFalse(v["digest"])
        # The digests found, and the beds' (one bed: the same in every run's JSON).
        self.assertIn("4 runs on 1/2 thread(s): a, b (bed 45654de65aef2e05)", text)

    def test_unreadable_input_fails(self):
        with tempfile.TemporaryDirectory() as d:
            bad = os.path.join(d, "compare.json")
            write_json(bad, {})
            p = subprocess.run([sys.executable, SCRIPT, bad], capture_output=True, text=True)
        self.assertEqual(p.returncode, 1)
        self.assertIn("lacks 'runs'", p.stderr)


if __name__ == "__main__":
    unittest.main()
