#!/usr/bin/python3
"""Unit tests of tools/sheardem_stats.py (run by scripts/ci-figures):  /usr/bin/python3 tools/test_sheardem_stats.py"""
import math
import os
import sys
import unittest

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import sheardem_stats as st  # noqa: E402


class StandardErrors(unittest.TestCase):
    def test_mean_se_of_independent_values(self):
        self.assertAlmostEqual(st.mean_se([1.0, 2.0, 3.0, 4.0]), math.sqrt(5.0 / 3.0) / 2.0, places=15)

    def test_block_se_is_the_cpp_block_mean_rule_on_whole_blocks(self):
        v = np.random.default_rng(1).normal(size=100)
        m = v.reshape(10, 10).mean(axis=1)  # core/stats.hpp block_mean: about the mean of all rows
        want = math.sqrt(((m - v.mean()) ** 2).sum() / (9 * 10))
        self.assertAlmostEqual(st.block_se(v), want, places=14)
        self.assertTrue(math.isnan(st.block_se(v[:9])))  # fewer rows than blocks

    def test_blocking_finds_the_correlated_error(self):
        g = np.random.default_rng(2)
        rho, n = 0.9, 1 << 14
        x = np.zeros(n)
        for i in range(1, n):
            x[i] = rho * x[i - 1] + g.normal()
        naive = st.mean_se(x)
        se, level = st.blocking_se(x, 8)
        # tau_int = (1 + rho) / (2 (1 - rho)) = 9.5: the true SE is sqrt(2 tau_int) = 4.4 x the naive one
        # (the largest over noisy levels overshoots a little)
        self.assertGreater(se / naive, 3.0)
        self.assertLess(se / naive, 9.0)
        self.assertGreater(level, 0)
        se1, level1 = st.blocking_se([1.0], 8)
        self.assertTrue(math.isnan(se1))
        self.assertEqual(level1, 0)

    def test_seed_ensemble_quotes_the_larger(self):
        close = st.seed_ensemble([1.0, 1.0 + 1e-6], [0.1, 0.1])  # two seeds agreeing by chance
        self.assertEqual(close["se"], close["se_within"])
        self.assertAlmostEqual(close["se_within"], math.sqrt(0.02) / 2, places=15)
        far = st.seed_ensemble([1.0, 3.0], [0.1, 0.1])
        self.assertEqual(far["se"], far["se_seeds"])
        self.assertAlmostEqual(far["se_seeds"], 1.0, places=15)
        self.assertEqual(far["mean"], 2.0)
        one = st.seed_ensemble([1.5], [0.2])
        self.assertIsNone(one["se_seeds"])
        self.assertEqual(one["se"], 0.2)
        self.assertEqual(st.quoted_se(0.3, float("nan")), 0.3)  # as std::max(scatter, within)


if __name__ == "__main__":
    unittest.main()
