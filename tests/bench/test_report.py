"""bench/liggghts/report.py (the summary of compare.sh, where README's "LIGGGHTS' time / ours" comes from) on
logs written here with figures chosen so that every printed number can be worked out by hand:
  ours, LIGGGHTS' law, 1 thread: two repetitions at 50.0 and 40.0 ns per particle-step -> the lowest, 40.0;
                        2 threads: 25.0 ns (CPU 48.0 ns);
  LIGGGHTS, 1000 atoms, 1000 steps: loop time 0.16 s on 1 rank -> 1e9 x 0.16 / (1000 x 1000) = 160.0 ns,
                        0.09 s on 2 ranks -> 90.0 ns; process CPU 0.20 + 0.02 s less a 0-step run's
                        0.05 + 0.01 s = 0.16 s -> 160.0 CPU ns on 1 rank;
so ours/LIGGGHTS = 40.0 / 160.0 = 0.250 (LIGGGHTS 4.00x the time) on 1 core and 25.0 / 90.0 = 0.278 (3.60x) on
2, CPU time ratio (ours 40.0 CPU ns) 40.0 / 160.0 = 0.250, and ours 2 threads against 1: 40.0 / 25.0 = 1.60x.
The agreement check passes with the same floor force and counts and fails (exit 1) with a floor force 2 %
off (its tolerance is 1 %).
"""
import os
import subprocess
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
REPORT = os.path.join(HERE, "..", "..", "bench", "liggghts", "report.py")


def ours_log(path, ns, cpu_ns, floor_force=0.5):
    with open(path, "w") as f:
        f.write(f"""law = stand-in | cylinder+floor
simd_level = avx2
threads = 1
particles = 1000
steps = 1000
ns_per_particle_step = {ns}
cpu_ns_per_particle_step = {cpu_ns}
rebuilds = 2
listed_pairs_per_particle = 5.5
start_floor_force_N = 0.5
start_pair_contacts = 2000
start_floor_contacts = 100
start_cylinder_contacts = 300
floor_force_N = {floor_force}
pair_contacts = 2000
floor_contacts = 100
cylinder_contacts = 300
contacts_per_particle = 4.4
time_maxrss_kb = 10240
""")


def liggghts_log(path, ranks, loop_s, steps, cpu=None, floor_force=0.5):
    rows = "       0     1000 0 0.5 4000 100 300\n"
    if steps:
        rows += f"    {steps}     1000 1e-10 {floor_force} 4000 100 300\n"
    text = (f"    Step    Atoms         KinEng             fb            nca            nfl            ncy\n{rows}"
            f"Loop time of {loop_s} on {ranks} procs for {steps} steps with 1000 atoms\n"
            "Ave neighs/atom = 5.5\nNeighbor list builds = 2\n")
    for u, s in cpu or []:
        text += f"time_maxrss_kb = 20480 time_cpu_s = {u} {s}\n"
    with open(path, "w") as f:
        f.write(text)


class ReportArithmetic(unittest.TestCase):
    def run_report(self, liggghts_floor_force=0.5):
        tmp = tempfile.TemporaryDirectory(prefix="report-test-")
        self.addCleanup(tmp.cleanup)
        d = self.dir = tmp.name
        ours_log(f"{d}/o1a.log", 50.0, 50.0)
        ours_log(f"{d}/o1b.log", 40.0, 40.0)
        ours_log(f"{d}/o2.log", 25.0, 48.0)
        liggghts_log(f"{d}/liggghts-1.rep1.log", 1, 0.16, 1000, [(0.20, 0.02)], liggghts_floor_force)
        liggghts_log(f"{d}/liggghts-2.rep1.log", 2, 0.09, 1000, [(0.10, 0.01), (0.10, 0.01)], liggghts_floor_force)
        liggghts_log(f"{d}/liggghts-setup-1.log", 1, 1e-6, 0, [(0.05, 0.01)])
        liggghts_log(f"{d}/liggghts-setup-2.log", 2, 1e-6, 0, [(0.05, 0.01), (0.05, 0.01)])
        with open(f"{d}/results.txt", "w") as f:
            f.write(f"case ours-matched 1 rep1 {d}/o1a.log load=0.1\n"
                    f"case ours-matched 2 rep1 {d}/o2.log load=0.1\n"
                    f"case liggghts 1 rep1 {d}/liggghts-1.rep1.log load=0.1\n"
                    f"case liggghts 2 rep1 {d}/liggghts-2.rep1.log load=0.1\n"
                    f"case ours-matched 1 rep2 {d}/o1b.log load=0.1\n")
        return subprocess.run(["/usr/bin/python3", REPORT, f"{d}/results.txt"], capture_output=True, text=True,
                              cwd=d)

    def test_ratios_are_ours_over_liggghts_of_the_lowest(self):
        out = self.run_report()
        self.assertEqual(out.returncode, 0, out.stdout + out.stderr)
        self.assertIn("ratio ours/LIGGGHTS, 1 thread(s)/rank(s): 40.0 / 160.0 ns per particle-step = 0.250  "
                      "(LIGGGHTS 4.00x the time; CPU time ratio 0.250)", out.stdout)
        self.assertIn("ratio ours/LIGGGHTS, 2 thread(s)/rank(s): 25.0 / 90.0 ns per particle-step = 0.278  "
                      "(LIGGGHTS 3.60x the time;", out.stdout)
        self.assertIn("ours-matched: 2 vs 1 thread(s)/rank(s): 1.60x faster", out.stdout)
        self.assertIn("SIMD level avx2", out.stdout)
        # The table's figure is the lowest repetition, and each repetition is listed.
        self.assertRegex(out.stdout, r"ours-matched\s+1\s+40\.0\s+\[50 \(load 0\.1\), 40 \(load 0\.1\)\]")
        # The same ratios, machine-readable beside results.txt (bench/issue19-avx2.sh's draft reads them).
        with open(os.path.join(self.dir, "ratios.tsv")) as f:
            self.assertEqual(f.read(), "threads\tours_ns\tliggghts_ns\tliggghts_over_ours\tchecks\n"
                                       "1\t40\t160\t4\tok\n2\t25\t90\t3.6\tok\n")

    def test_a_floor_force_two_percent_off_fails_the_agreement(self):
        out = self.run_report(liggghts_floor_force=0.51)
        self.assertEqual(out.returncode, 1, out.stdout + out.stderr)
        self.assertIn("FAILED (1 % in force", out.stdout)
        with open(os.path.join(self.dir, "ratios.tsv")) as f:
            self.assertEqual([line.split("\t")[-1] for line in f.read().splitlines()[1:]], ["failed", "failed"])


if __name__ == "__main__":
    unittest.main()
