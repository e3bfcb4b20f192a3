"""data/plots/stereoped_plot.py: 16 series (every compare variant) stay distinguishable, and a
spec it cannot draw names the file and exits 2. Usage: plot_script_test.py PATH/stereoped_plot.py
"""
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import unittest

SCRIPT = sys.argv.pop(1)
spec = importlib.util.spec_from_file_location("stereoped_plot", SCRIPT)
plot = importlib.util.module_from_spec(spec)
spec.loader.exec_module(plot)


class SeriesStyles(unittest.TestCase):
    def test_sixteen_series_differ_in_colour_and_marker(self):
        styles = [plot.series_style(i) for i in range(16)]
        pairs = {(s["color"], s["marker"]) for s in styles}
        self.assertEqual(len(pairs), 16)
        # Series 10..15 reuse the first colours, so they must change line style as well.
        for i in range(10, 16):
            self.assertEqual(styles[i]["color"], styles[i - 10]["color"])
            self.assertNotEqual(styles[i]["linestyle"], styles[i - 10]["linestyle"])

    def test_a_bad_spec_names_the_file(self):
        with tempfile.TemporaryDirectory() as d:
            path = os.path.join(d, "x.plot.json")
            with open(path, "w") as f:
                json.dump({"kind": "curves", "png": os.path.join(d, "x.png")}, f)
            r = subprocess.run([sys.executable, SCRIPT, path], capture_output=True, text=True)
            if "matplotlib is not installed" in r.stderr:
                self.assertEqual(r.returncode, 3)
                if os.environ.get("CI") == "true":
                    self.fail("python3-matplotlib is missing")
                self.skipTest("python3-matplotlib is missing")
            self.assertEqual(r.returncode, 2, r.stderr)
            self.assertIn(path, r.stderr)
            self.assertIn('"x_range"', r.stderr)
            self.assertFalse(os.path.exists(os.path.join(d, "x.png")))


if __name__ == "__main__":
    unittest.main()
