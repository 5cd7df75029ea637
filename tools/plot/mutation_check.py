#!/usr/bin/python3
"""Mutation check of test_sheardem_plot.py: each deliberate bug below must make its tests fail
(CAUGHT). Restores every file after each run.  /usr/bin/python3 tools/plot/mutation_check.py [NAME...]"""
import os
import subprocess
import sys

os.chdir(os.path.join(os.path.dirname(os.path.realpath(__file__)), "..", ".."))
P = "tools/plot/sheardem_plot/"
S = "tools/synthetic/gaussian_field.py"
bugs = [
 ("no_estimator", P+"analysis.py", "def grid_step(kx):", "def set_anisotropy():\n    pass\n\n\ndef grid_step(kx):", ["StageNumbers.test_no_python_anisotropy_estimator_left"]),
 ("A read from legacy", P+"h5io.py", 'self.A_j3 = _scalar(f, "anisotropy_index")', 'self.A_j3 = _scalar(f, "anisotropy/legacy_index")', ["StageNumbers.test_quotes_the_file_not_the_map"]),
 ("v1 accepted", P+"h5io.py", '"sheardem-spectrum") < 2:', '"sheardem-spectrum") < 1:', ["StageNumbers.test_version_1_refused_with_the_reason"]),
 ("errors defaulted", P+"h5io.py", '{k: _scalar(f, f"errors/{k}") for k in', '{k: (_scalar(f, f"errors/{k}") if f"errors/{k}" in f else float("nan")) for k in', ["StageNumbers.test_missing_v2_dataset_names_it"]),
 ("systematic ignored", P+"analysis.py", 'sys_ = float(systematic) if systematic is not None and np.isfinite(systematic) else 0.0', 'sys_ = 0.0', ["StageNumbers.test_verdicts"]),
 ("converged ignored", P+"analysis.py", '    if not converged:\n        v = "inconclusive"', '    if False:\n        v = "inconclusive"', ["StageNumbers.test_verdicts", "Check.test_short_blocks_and_unconverged_fit_are_said"]),
 ("spectrum --require rc", P+"figures.py", 'return verdict, 1 if bad else 0', 'return verdict, 0', ["StageNumbers.test_spectrum_require_quadrupole_exit_status"]),
 ("fig3 validity ignored", P+"fig3.py", 'valid = val["k_limit"] if (val["usable"] and name == "paper E1") else (km_th if name != "paper E1" else None)', 'valid = km_th', ["TheoryFig3.test_fig3_ratio_from_stage_numbers_on_valid_shells", "TheoryFig3.test_fig3_without_validity_gives_no_agreement_number"]),
 ("no floor under A_theory", P+"analysis.py", "big = abs(At) >= a_floor", "big = At != 0", ["TheoryFig3.test_theory_near_zero_is_never_divided_by", "TheoryFig3.test_agreement_number_with_band_and_seeds"]),
 ("theory band ignored", P+"analysis.py", "bv = [b[key] for b in band if _finite(b.get(key))] + ([v] if _finite(v) else [])", "bv = [v] if _finite(v) else []", ["TheoryFig3.test_agreement_number_with_band_and_seeds"]),
 ("seed scatter ignored", P+"analysis.py", "se_md = max([x for x in (se_sh, se_seeds) if _finite(x)], default=None)", "se_md = se_sh", ["TheoryFig3.test_agreement_number_with_band_and_seeds"]),
 ("band nominal of another closure", P+"fig3.py", "cand = [(m, r) for m, r in mine if m.mu_c_shift_se == 0 and m.omega_block]", "cand = mine", ["TheoryFig3.test_agreement_number_with_band_and_seeds"]),
 ("stage rc unchecked", P+"stage.py", '    if r.returncode != 0:\n', '    if False:\n', ["TheoryFig3.test_stage_error_is_an_input_error"]),
 ("verdict on the j >= 3 index", P+"analysis.py", 'v = anisotropy_verdict(b["A"], b["A_se"], nsig, a_min, b["systematic"], spec.aniso["converged"])', 'v = anisotropy_verdict(spec.A_j3, spec.A_j3_se, nsig, a_min, spec.systematic_j3, spec.aniso["converged"])', ["Bands.test_large_band_is_the_verdict_not_the_j3_index", "Bands.test_figures_and_check_print_the_large_band", "Bands.test_null_file_is_not_present", "Check.test_require_quadrupole_uses_the_large_band"]),
 ("verdict on the box band", P+"analysis.py", 'return band_verdict(spec, "large", nsig, a_min)', 'return band_verdict(spec, "box", nsig, a_min)', ["Bands.test_null_file_is_not_present"]),
 ("band systematic ignored", P+"analysis.py", 'v = anisotropy_verdict(b["A"], b["A_se"], nsig, a_min, b["systematic"],', 'v = anisotropy_verdict(b["A"], b["A_se"], nsig, a_min, None,', ["Bands.test_null_file_is_not_present"]),
 ("headline from j3", P+"h5io.py", '"headline": {"band": HEADLINE_BAND, "A": L["A"],', '"headline": {"band": HEADLINE_BAND, "A": self.A_j3,', ["Bands.test_large_band_is_the_verdict_not_the_j3_index"]),
 ("old file crashes", P+"h5io.py", '    if "anisotropy/bands" not in f:\n        return {n: _missing_band() for n in BANDS}, NO_BANDS', '    if False:\n        return {n: _missing_band() for n in BANDS}, NO_BANDS', ["Bands.test_old_file_without_bands_loads"]),
 ("partial bands unnamed", P+"h5io.py", 'raise KeyError(f"{where}/{k}")', 'raise KeyError(k)', ["Bands.test_partial_band_layout_names_it"]),
 ("old file check silent", P+"checks.py", '    if b["missing"]:\n        return s.bands_note', '    if False:\n        return s.bands_note', ["Bands.test_old_file_without_bands_loads"]),
 ("check --require-no ignored", P+"checks.py", '        if require == "not present":\n            return False,', '        if False:\n            return False,', ["Bands.test_figures_and_check_print_the_large_band"]),
 ("spectrum --require-no ignored", P+"figures.py", 'elif require == "not present" and o["verdict"] == "present":', 'elif False:', ["Bands.test_figures_and_check_print_the_large_band"]),
 ("spectrum --require-no passes NaN", P+"figures.py", 'elif require == "not present" and not np.isfinite(o["headline"]["A"]):', 'elif False:', ["Bands.test_old_file_without_bands_loads"]),
 ("fig2 title on j3", P+"figures.py", 'title = f"({li}) " + _deck_label(s.phi, s.rate) + "\\n" + band_text(v)', 'title = f"({li}) " + _deck_label(s.phi, s.rate) + "\\n" + f"A = {pm(s.A_j3, s.A_j3_se)}"', ["Bands.test_figures_and_check_print_the_large_band"]),
 ("stage bands dropped", P+"stage.py", '"bands": _bands(d),', '"bands": None,', ["Bands.test_stage_bands_of_a_theory_map"]),
 ("no consistency check", P+"checks.py", '    if not _j3_consistent(s):', '    if False:', ["Check.test_sign_flip_must_be_consistent"]),
 ("no blocks warning", P+"h5io.py", 'if e["blocks_long_enough"] < 0.5:', 'if e["blocks_long_enough"] < -1:', ["Check.test_short_blocks_and_unconverged_fit_are_said"]),
 ("theory all shells", P+"checks.py", 'use = an.shells_below(k, val["k_limit"])', 'use = np.ones_like(k, dtype=bool)', ["Check.test_theory_checks"]),
 ("theory silent pass without validity", P+"analysis.py", '''    if validity is None:
        return {"usable": False,''', '''    if validity is None:
        validity = {"k_exceptional": 1e9, "max_eps_a": 0.0}
    if validity is None:
        return {"usable": False,''', ["Check.test_theory_checks"]),
 ("theory max_eps_a ignored", P+"analysis.py", 'if mea >= 1.0:', 'if mea >= 1e9:', ["Check.test_theory_checks"]),
 ("skips count as passes", P+"checks.py", 'and any(not i.get("skipped") for i in self.items)', 'and bool(self.items)', ["Check.test_a_check_of_skips_only_fails"]),
 ("fig1 no run spectrum", P+"figures.py", 'p = os.path.join(rundir, "spectrum.h5")\n        if not', 'p = os.path.join(rundir, "spectrum_run.h5")\n        if not', ["Figures.test_fig1_json_quotes_the_run_spectrum"]),
 ("fig2 drops tau", P+"figures.py", '''        num = s.anisotropy_summary()
        num.pop("shells")
        panels.append({"panel": li''', '''        num = s.anisotropy_summary()
        num.pop("shells")
        num.pop("tau_int_samples")
        panels.append({"panel": li''', ["Figures.test_fig2_sweep_layout_rows_phi_columns_rate"]),
 ("generator cos 2", S, "(1.0 + a0 * np.cos(4 * th))", "(1.0 + a0 * np.cos(2 * th))", ["SyntheticField.test_planted_and_isotropic_mode_variances", "SyntheticField.test_field_at_particles_has_the_planted_ratio"]),
 ("generator sigma = var", S, "sigma = np.sqrt(var * (u_rms ** 2 / 2.0) / var.sum())", "sigma = var * np.sqrt((u_rms ** 2 / 2.0) / var.sum())", ["SyntheticField.test_field_at_particles_has_the_planted_ratio"]),
 ("generator seed ignored", S, "rng = np.random.default_rng(seed)", "rng = np.random.default_rng()", ["SyntheticField.test_dump_layout_and_seed"]),
 ("generator box tilt missing", S, 'fh.write(f"ITEM: BOX BOUNDS xy xz yz pp pp pp\\n0 {L!r} 0\\n', 'fh.write(f"ITEM: BOX BOUNDS xy xz yz pp pp pp\\n0 {L!r}\\n', ["SyntheticField.test_dump_layout_and_seed"]),
]
only = sys.argv[1:]
for name, path, old, new, tests in bugs:
    if only and name not in only:
        continue
    src = open(path).read()
    assert src.count(old) == 1, (name, src.count(old))
    open(path, "w").write(src.replace(old, new))
    try:
        r = subprocess.run(["/usr/bin/python3", "-m", "unittest"] + [f"test_sheardem_plot.{t}" for t in tests],
                           cwd="tools/plot", capture_output=True, text=True)
        res = r.stderr.strip().splitlines()[-1]
        print(f"{'CAUGHT' if r.returncode else 'MISSED'}  {name:40s} {', '.join(tests)} -> {res}", flush=True)
    finally:
        open(path, "w").write(src)
