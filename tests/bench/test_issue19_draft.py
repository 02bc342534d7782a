"""bench/issue19_draft.py, the verdicts of bench/issue19-avx2.sh's BENCHMARKS.md draft, on synthetic output
folders: each goal met at its bound and not met just past it (LIGGGHTS' time / ours >= 4x, the base case
<= 150 s, the paper profile <= 7200 s summed over its pieces), "not resolved" where the comparison's agreement
checks failed, the base case was another size or a paper piece was lost, "not measured" where a step has not
finished, and the label of figures from an AVX-512 CPU.

Run: /usr/bin/python3 -m unittest discover -s tests/bench -p "test_*.py" (CTest: bench_python_tools_on_hand_worked_inputs).
"""
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "bench"))
import issue19_draft as draft  # noqa: E402

SCENE = os.path.join(HERE, "..", "..", "study", "scenes", "cylinder.yaml")  # 45000 particles in 9 batches


def folder(test, kind="avx2-only", dem_simd="unset", level="avx2", ratios=((1, 4.2, "ok"), (2, 4.5, "ok")),
           base_s=140.0, base=("45000", "9"), paper=((0, 3600),), performance=True, paper_done=True):
    """An output folder as bench/issue19-avx2.sh leaves it; paper: (start, end or None) per attempt, epoch s."""
    tmp = tempfile.TemporaryDirectory(prefix="issue19-draft-")
    test.addCleanup(tmp.cleanup)
    out = tmp.name
    os.makedirs(os.path.join(out, "done"))
    with open(os.path.join(out, "machine.tsv"), "w") as f:
        f.write(f"key\tvalue\nmodel\tStand-in\ncores\t2\ncpu_flags\tfma avx2\nkind\t{kind}\ndem_simd\t{dem_simd}\n"
                "commit\tabc1234\nchanged_files\t0\n")
    events = ["step\tevent\tutc\tepoch_s\trc"]
    if performance:
        os.makedirs(os.path.join(out, "performance"))
        with open(os.path.join(out, "performance", "ratios.tsv"), "w") as f:
            f.write("threads\tours_ns\tliggghts_ns\tliggghts_over_ours\tchecks\n")
            for t, r, checks in ratios:
                f.write(f"{t}\t10\t{10 * r}\t{r}\t{checks}\n")
        with open(os.path.join(out, "performance", "summary.tsv"), "w") as f:
            f.write(f"key\tvalue\nsimd_level\t{level}\nbase_particles\t{base[0]}\nbase_batches\t{base[1]}\n"
                    f"base_case_s\t{base_s}\nprofile\tquick\nprofile_s\t200\n"
                    f"ratios_file\t{os.path.join(out, 'performance', 'ratios.tsv')}\n")
        open(os.path.join(out, "done", "performance"), "w").close()
        events += ["performance\tstart\tt\t0\t", "performance\tend\tt\t600\t0"]
    for start, end in paper:
        events.append(f"paper\tstart\tt\t{start}\t")
        events.append(f"paper\tend\tt\t{end}\t0" if end is not None else "paper\tlost\tt\t0\t")
    if paper_done:
        open(os.path.join(out, "done", "paper"), "w").close()
    with open(os.path.join(out, "steps.tsv"), "w") as f:
        f.write("\n".join(events) + "\n")
    return out


def verdicts(out):
    table, notes, _, _ = draft.rows(out, SCENE)
    return [r["verdict"] for r in table], table, notes


class Goals(unittest.TestCase):
    def test_at_the_bounds_met(self):
        v, table, _ = verdicts(folder(self, ratios=((1, 4.0, "ok"), (2, 4.0, "ok")), base_s=150.0,
                                      paper=((0, 7200),)))
        self.assertEqual(v, ["**met**", "**met**", "**met**", "reported only", "**met**"])
        self.assertIn("2 h 00 min 00 s (in one piece", table[4]["measured"])

    def test_just_past_the_bounds_not_met(self):
        v, _, _ = verdicts(folder(self, ratios=((1, 3.99, "ok"), (2, 3.999, "ok")), base_s=150.5,
                                  paper=((0, 7201),)))
        self.assertEqual(v, ["**not met**", "**not met**", "**not met**", "reported only", "**not met**"])

    def test_the_paper_profile_is_the_sum_of_its_pieces(self):
        v, table, _ = verdicts(folder(self, paper=((0, 3600), (4000, 7601))))
        self.assertEqual(v[4], "**not met**")  # 3600 + 3601 s: over 2 h although each piece is under
        self.assertIn("the sum of 2 pieces", table[4]["measured"])

    def test_a_mixed_run_judges_each_row_alone(self):
        v, _, _ = verdicts(folder(self, ratios=((1, 3.9, "ok"), (2, 4.2, "ok")), base_s=200.0, paper=((0, 5000),)))
        self.assertEqual(v, ["**met**", "**not met**", "**not met**", "reported only", "**met**"])


class NotJudged(unittest.TestCase):
    def test_failed_agreement_checks_leave_the_ratio_not_resolved(self):
        v, _, _ = verdicts(folder(self, ratios=((1, 5.0, "failed"), (2, 5.0, "failed"))))
        self.assertEqual(v[:2], ["not resolved (the agreement checks failed)"] * 2)

    def test_another_size_is_not_the_base_case(self):
        v, _, _ = verdicts(folder(self, base_s=10.0, base=("5000", "1")))
        self.assertTrue(v[2].startswith("not resolved (not the base case"), v[2])
        # The LIGGGHTS comparison ran on that fill's packing, not the base packing.
        self.assertTrue(all(x.startswith("not resolved (not the base packing") for x in v[:2]), v[:2])

    def test_a_lost_piece_leaves_the_paper_profile_not_resolved(self):
        v, table, _ = verdicts(folder(self, paper=((0, None), (100, 200))))
        self.assertEqual(v[4], "not resolved (a lost piece's time is not known)")
        self.assertIn("1 lost", table[4]["measured"])

    def test_unfinished_steps_are_not_measured(self):
        v, _, _ = verdicts(folder(self, performance=False, paper=((0, 100),), paper_done=False))
        self.assertEqual(v, ["not measured"] * 4 + ["not measured (the paper step has not finished)"])


class Labels(unittest.TestCase):
    def test_avx2_lanes_of_an_avx512_cpu_are_a_stand_in(self):
        v, _, notes = verdicts(folder(self, kind="avx512", dem_simd="avx2"))
        self.assertEqual(v[2], "**met** (stand-in: AVX2 lanes of an AVX-512 CPU)")
        self.assertTrue(any("a stand-in for an AVX2-only machine" in n for n in notes))

    def test_avx512_figures_say_so(self):
        v, _, notes = verdicts(folder(self, kind="avx512", level="avx512"))
        self.assertEqual(v[0], "**met** (AVX-512 figures, not the issue's AVX2-only ones)")

    def test_a_lowered_level_on_an_avx2_machine_says_so(self):
        v, _, _ = verdicts(folder(self, level="baseline"))
        self.assertEqual(v[2], "**met** (SIMD level in use baseline, not avx2)")


class Program(unittest.TestCase):
    def test_writes_the_draft_and_refuses_a_folder_that_is_not_one(self):
        out = folder(self)
        r = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "..", "..", "bench", "issue19_draft.py"), out],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        with open(os.path.join(out, "BENCHMARKS-draft.md")) as f:
            text = f.read()
        self.assertIn("| base case end to end, 2 threads (`make performance`) | 2 min 20 s (45000 particles in 9 "
                      "batches) | <= 2 min 30 s | **met** |", text)
        with tempfile.TemporaryDirectory() as empty:
            r = subprocess.run(["/usr/bin/python3", os.path.join(HERE, "..", "..", "bench", "issue19_draft.py"),
                                empty], capture_output=True, text=True)
            self.assertEqual(r.returncode, 1)
            self.assertIn("machine.tsv not found", r.stderr)


if __name__ == "__main__":
    unittest.main()
