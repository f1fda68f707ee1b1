"""`lfd plot`: learning-curve CSV files drawn as SVG (docs/curves.md)."""

import os
import unittest
import xml.etree.ElementTree as ET

from _common import CLI, CliTestCase, run_cli as run

SVG = "{http://www.w3.org/2000/svg}"
HEADER = ["steps", "wall_seconds", "train_return", "train_success", "eval_return", "eval_std",
          "eval_success", "eval_length", "policy_loss"]




def points(element):
    """The (x, y) pairs of a polyline or polygon."""
    out = []
    for pair in element.get("points").split():
        x, y = pair.split(",")
        out.append((float(x), float(y)))
    return out


class PlotTest(CliTestCase):
    def write_curve(self, name, rows, header=HEADER):
        """rows: dicts of column -> value (missing or None = empty cell)."""
        with open(self.path(name), "w") as f:
            f.write(",".join(header) + "\n")
            for row in rows:
                cells = []
                for c in header:
                    v = row.get(c)
                    cells.append("" if v is None else "%.9g" % v)
                f.write(",".join(cells) + "\n")
        return self.path(name)

    def plot(self, *args):
        proc = run("plot", *args, cwd=self.dir)
        self.assertEqual(proc.returncode, 0, "stdout:\n%s\nstderr:\n%s" % (proc.stdout,
                                                                            proc.stderr))
        return proc

    def parse(self, name):
        root = ET.parse(self.path(name)).getroot()
        self.assertEqual(root.tag, SVG + "svg")
        return root

    def panels(self, root):
        return {g.get("data-y"): g for g in root.iter(SVG + "g") if g.get("class") == "panel"}

    def of_class(self, element, tag, cls):
        return [e for e in element.iter(SVG + tag) if e.get("class") == cls]

    def legend(self, root):
        legend = [g for g in root.iter(SVG + "g") if g.get("class") == "legend"]
        self.assertEqual(len(legend), 1)
        return [t.text for t in self.of_class(legend[0], "text", "legend-label")]

    def test_groups_seeds_draws_a_mean_line_per_group_and_a_band_for_seeds(self):
        for seed in range(3):
            self.write_curve("ppo_seed%d.csv" % seed, [
                {"steps": 1000 * i, "wall_seconds": 0.5 * i, "train_return": -100 + 5 * i + seed,
                 "eval_return": -90 + 4 * i + 2 * seed, "policy_loss": 1.0 / i}
                for i in range(1, 11)])
        self.write_curve("trpo-s1.csv", [
            {"steps": 2000 * i, "train_return": -100 + 2 * i, "eval_return": -95 + i}
            for i in range(1, 6)])
        self.plot("ppo_seed0.csv", "ppo_seed1.csv", "ppo_seed2.csv", "trpo-s1.csv",
                  "-o", "c.svg", "--y", "eval_return,train_return", "--title", "PPO & TRPO")
        root = self.parse("c.svg")
        self.assertEqual(self.legend(root), ["ppo", "trpo"])
        titles = [t.text for t in self.of_class(root, "text", "title")]
        self.assertEqual(titles, ["PPO & TRPO"])
        panels = self.panels(root)
        self.assertEqual(sorted(panels), ["eval_return", "train_return"])
        for name, panel in panels.items():
            lines = self.of_class(panel, "polyline", "mean")
            self.assertEqual([l.get("data-group") for l in lines], ["ppo", "trpo"], name)
            bands = self.of_class(panel, "polygon", "band")
            self.assertEqual([b.get("data-group") for b in bands], ["ppo"], name)
            # Distinct colours per group.
            self.assertNotEqual(lines[0].get("stroke"), lines[1].get("stroke"))
            self.assertEqual(bands[0].get("fill"), lines[0].get("stroke"))
            # Increasing data: x grows left to right, y goes up (SVG y falls).
            for line in lines:
                pts = points(line)
                self.assertGreater(len(pts), 1)
                for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
                    self.assertGreater(x1, x0)
                    self.assertLess(y1, y0)
            # Same steps in every seed: the mean of three runs is at each x,
            # the band spans the lowest and highest seed.
            ppo = points(lines[0])
            self.assertEqual(len(ppo), 10)
            band = points(bands[0])
            self.assertEqual(len(band), 20)
            upper, lower = band[:10], band[10:][::-1]
            for (x, y), (ux, uy), (lx, ly) in zip(ppo, upper, lower):
                self.assertAlmostEqual(x, ux, places=1)
                self.assertAlmostEqual(x, lx, places=1)
                self.assertLess(uy, y)  # higher value, smaller SVG y
                self.assertGreater(ly, y)
                # Seeds are evenly spaced, so the mean is mid-band.
                self.assertAlmostEqual(y, (uy + ly) / 2, delta=0.02)
            self.assertEqual(len(points(lines[1])), 5)
        # Axis ticks and labels are there.
        eval_panel = panels["eval_return"]
        ticks = [t.text for t in self.of_class(eval_panel, "text", "tick")]
        self.assertIn("10k", ticks)
        self.assertNotIn("0", ticks, "the x axis starts at the first row (1000), not at 0")
        labels = [t.text for t in self.of_class(eval_panel, "text", "axis-label")]
        self.assertEqual(labels, ["steps", "eval return"])
        # The x axis ends at the data: the longest run's first and last
        # points sit on the frame's left and right edges.
        frame = self.of_class(eval_panel, "rect", "frame")[0]
        left = float(frame.get("x"))
        right = left + float(frame.get("width"))
        xs = [x for line in self.of_class(eval_panel, "polyline", "mean") for x, _ in points(line)]
        self.assertAlmostEqual(min(xs), left, places=1)
        self.assertAlmostEqual(max(xs), right, places=1)

    def test_mean_is_taken_on_the_shared_range_and_skips_empty_cells(self):
        # Run 1 has values at 0, 10, ..., 100; run 2 at 55, 65, ..., 145 (its
        # eval cells at 50, 60, ... are empty); "ref" is a copy of run 1 drawn
        # on the same axes.
        rows = [{"steps": s, "eval_return": s} for s in range(0, 101, 10)]
        self.write_curve("x_seed1.csv", rows)
        self.write_curve("ref.csv", rows)
        self.write_curve("x_seed2.csv", [
            {"steps": s, "train_return": 0, "eval_return": s + 20 if (s // 5) % 2 else None}
            for s in range(50, 151, 5)])
        self.plot("x_seed1.csv", "x_seed2.csv", "ref.csv", "-o", "m.svg")
        root = self.parse("m.svg")
        self.assertEqual(self.legend(root), ["x", "ref"])
        panel = self.panels(root)["eval_return"]
        mean, ref = self.of_class(panel, "polyline", "mean")
        self.assertEqual(mean.get("data-group"), "x")
        pts, rpts = points(mean), points(ref)
        self.assertEqual(len(rpts), 11)
        # The shared range is [55, 100]: the union of run 1's x (60, ..., 100)
        # and run 2's (55, ..., 95).
        self.assertEqual(len(pts), 10)
        self.assertAlmostEqual(pts[0][0], (rpts[5][0] + rpts[6][0]) / 2, delta=0.02)
        self.assertAlmostEqual(pts[-1][0], rpts[10][0], delta=0.02)
        # At 60: run 1 has 60, run 2 interpolates 75..85 to 80; the mean, 70,
        # is drawn where ref's value 70 is.
        self.assertAlmostEqual(pts[1][0], rpts[6][0], delta=0.02)
        self.assertAlmostEqual(pts[1][1], rpts[7][1], delta=0.02)
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
            self.assertGreater(x1, x0)
            self.assertLess(y1, y0)
        (band,) = self.of_class(panel, "polygon", "band")
        self.assertEqual(band.get("data-group"), "x")
        self.assertEqual(len(points(band)), 20)

    def test_seed_parts_of_file_names(self):
        rows = [{"steps": 1, "eval_return": 1}, {"steps": 2, "eval_return": 2}]
        names = ["a_seed1.csv", "b-s1.csv", "a_seed2.csv", "b-s2.csv", "seed3_c.csv",
                 "c.seed4.csv", "d.csv", "hopper_s5_ppo.csv", "dress1.csv"]
        for name in names:
            self.write_curve(name, rows)
        os.mkdir(self.path("other"))
        self.write_curve(os.path.join("other", "d_seed1.csv"), rows)
        self.plot(*names, os.path.join("other", "d_seed1.csv"), "-o", "g.svg")
        root = self.parse("g.svg")
        self.assertEqual(self.legend(root),
                         ["a", "b", "c", "d", "hopper_ppo", "dress1", "other/d"])
        bands = self.of_class(root, "polygon", "band")
        self.assertEqual([b.get("data-group") for b in bands], ["a", "b", "c"])
        # --y may be repeated too.
        self.plot("d.csv", "-o", "y.svg", "--y", "eval_return", "--y", "steps")
        self.assertEqual(sorted(self.panels(self.parse("y.svg"))), ["eval_return", "steps"])

    def test_a_column_that_falls_draws_a_falling_line(self):
        self.write_curve("loss.csv", [{"steps": i, "policy_loss": 10.0 / i} for i in
                                      range(1, 30)])
        self.plot("loss.csv", "-o", "l.svg", "--y", "policy_loss", "--x", "steps")
        (line,) = self.of_class(self.parse("l.svg"), "polyline", "mean")
        pts = points(line)
        for (x0, y0), (x1, y1) in zip(pts, pts[1:]):
            self.assertGreater(x1, x0)
            self.assertGreater(y1, y0)

    def test_output_is_deterministic(self):
        for seed in (1, 2):
            self.write_curve("r-s%d.csv" % seed, [{"steps": 100 * i, "eval_return": i * seed}
                                                  for i in range(1, 8)])
        self.plot("r-s1.csv", "r-s2.csv", "-o", "one.svg")
        self.plot("r-s1.csv", "r-s2.csv", "-o", "two.svg")
        with open(self.path("one.svg"), "rb") as a, open(self.path("two.svg"), "rb") as b:
            self.assertEqual(a.read(), b.read())

    def test_errors(self):
        self.write_curve("ok.csv", [{"steps": 1, "eval_return": 1}, {"steps": 2,
                                                                     "eval_return": 2}])
        # A missing column is named, with the file's columns.
        proc = run("plot", "ok.csv", "-o", "x.svg", "--y", "bogus_loss", cwd=self.dir)
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("LFD_E_INVALID_ARGUMENT", proc.stderr)
        self.assertIn("bogus_loss", proc.stderr)
        self.assertIn("ok.csv", proc.stderr)
        self.assertIn("steps, wall_seconds, train_return", proc.stderr)
        self.assertFalse(os.path.exists(self.path("x.svg")))
        proc = run("plot", "ok.csv", "-o", "x.svg", "--x", "time", cwd=self.dir)
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("'time'", proc.stderr)
        # A header without rows.
        self.write_curve("empty.csv", [])
        proc = run("plot", "empty.csv", "-o", "x.svg", cwd=self.dir)
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("empty.csv", proc.stderr)
        self.assertIn("no data rows", proc.stderr)
        # A column without any value.
        proc = run("plot", "ok.csv", "-o", "x.svg", "--y", "eval_std", cwd=self.dir)
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("eval_std", proc.stderr)
        self.assertIn("no values", proc.stderr)
        # A malformed row.
        with open(self.path("bad.csv"), "w") as f:
            f.write("steps,eval_return\n1,2\n3,x\n")
        proc = run("plot", "bad.csv", "-o", "x.svg", cwd=self.dir)
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("LFD_E_FORMAT", proc.stderr)
        self.assertIn("line 3", proc.stderr)
        # An existing output needs --force.
        self.plot("ok.csv", "-o", "x.svg")
        proc = run("plot", "ok.csv", "-o", "x.svg", cwd=self.dir)
        self.assertEqual(proc.returncode, 1, proc.stderr)
        self.assertIn("--force", proc.stderr)
        self.plot("ok.csv", "-o", "x.svg", "--force")
        self.parse("x.svg")


if __name__ == "__main__":
    unittest.main()
