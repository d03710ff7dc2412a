#!/usr/bin/env python3
"""Self-test of task_volume_scaling_ratios.py (exit 0 = ok)."""
import os
import sys
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from task_volume_scaling_ratios import scaling_ratios  # noqa: E402


def result(ranks, cpu, seconds, split=0):
    return {"params": {"ranks": ranks, "cpu": cpu, "size": 512, "block": 32, "split": split, "helper": 1},
            "runs": [{"seconds": s, "helper_tasks": 7} for s in seconds]}


class ScalingRatiosTest(unittest.TestCase):
    def test_ratios_are_of_runs_made_together_not_of_medians(self):
        # Core 0 slows down after the first round; the 2-rank runs with it.
        rows = scaling_ratios([result(1, 0, [1, 4, 4]), result(1, 1, [2, 2, 2]),
                               result(2, "any", [0.5, 2, 1])])
        self.assertEqual(len(rows), 1)
        self.assertEqual(rows[0]["seconds"], 1)
        self.assertEqual(rows[0]["ratios"][0], 2)  # pairs 2, 2, 4 (medians would give 4)
        self.assertEqual(rows[0]["ratios"][1], 2)  # pairs 4, 1, 2
        self.assertEqual(rows[0]["helper_tasks"], 7)

    def test_a_missing_or_short_single_rank_run_is_an_error(self):
        with self.assertRaisesRegex(ValueError, "core 1"):
            scaling_ratios([result(1, 0, [1, 1]), result(2, "any", [0.5, 0.5])])
        with self.assertRaisesRegex(ValueError, "as many repetitions"):
            scaling_ratios([result(1, 0, [1]), result(1, 1, [1]), result(2, "any", [0.5, 0.5])])


if __name__ == "__main__":
    unittest.main()
