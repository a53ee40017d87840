"""A fit's findings in words: what `sphcut fit` prints (identify.fit computes them)."""


def report_lines(body):
    """The lines that say what a fit found (fit.json body): warnings, points left out, the
    optimum, what the forces' scatter leaves identified, the valley, the weighted fit."""
    out = [f"warning: {w}" for w in body["warnings"]]
    for x in body["excluded"]:
        out.append(f"excluded (μ0 = {x['mu0']:g}, q = {x['q']:g}): {x['status']}"
                   f"{': ' + x['reason'] if x['reason'] else ''}")
    out.append(f"{body['case_name']}: μ0 = {body['mu0']:.4g}, q = {body['q']:.4g}, "
               f"δF̂ = {100 * body['err_F']:.2f} % on the surface "
               f"(δFc = {100 * body['err_Fc']:.1f} %, δFt = {100 * body['err_Ft']:.1f} %); "
               f"query grid: μ0 = {body['query_mu0']:.4g}, q = {body['query_q']:.4g}; "
               f"best sample: μ0 = {body['sample_mu0']:g}, q = {body['sample_q']:g}, "
               f"δF̂ = {100 * body['sample_err_F']:.2f} %")
    if body["mu0_interval"]:
        (m0, m1), (q0, q1) = body["mu0_interval"], body["q_interval"]
        line = (f"within the forces' scatter (δF̂ ± {100 * body['noise_err_F']:.1f} %): "
                f"μ0 in [{m0:.3g}, {m1:.3g}], q in [{q0:.3g}, {q1:.3g}]")
        if (q0, q1) == (body["q_grid"][0], body["q_grid"][-1]):
            line += "; q is not identified (the whole axis)"
        if (m0, m1) == (body["mu0_grid"][0], body["mu0_grid"][-1]):
            line += "; μ0 is not identified (the whole axis)"
        out.append(line)
    if body["mu0_given_q"]:
        v = body["mu0_given_q"]
        mid = v[len(v) // 2]
        out.append(f"valley of the surface (best μ0 at a given q): μ0 = {v[0][1]:.3g} at "
                   f"q = {v[0][0]:.3g}, {mid[1]:.3g} at q = {mid[0]:.3g}, {v[-1][1]:.3g} at "
                   f"q = {v[-1][0]:.3g} (all of it in fit.json: mu0_given_q)")
    if body["weighted_mu0"] is not None:
        (m0, m1), (q0, q1) = body["weighted_mu0_interval"], body["weighted_q_interval"]
        out.append(f"weighted fit ({body['weighted_model']}; each force by its scatter about "
                   f"it, σFc = {body['sigma_Fc']:.2g}, σFt = {body['sigma_Ft']:.2g} N/mm): "
                   f"μ0 = {body['weighted_mu0']:.4g}, q = {body['weighted_q']:.4g}, "
                   f"χ² = {body['chi2_min']:.2g}; 68 % region μ0 in [{m0:.3g}, {m1:.3g}], "
                   f"q in [{q0:.3g}, {q1:.3g}]")
    return out


def verification_line(v):
    """One line on the re-simulation at the optimum (sweep.verify_optimum's result)."""
    if v["status"] == "complete":
        return (f"verified at the optimum: Fc = {v['Fc']:.1f}, Ft = {v['Ft']:.1f} N/mm, "
                f"δFc = {100 * v['err_Fc']:.1f} %, δFt = {100 * v['err_Ft']:.1f} % "
                f"→ {v['file']}")
    return f"verification run {v['status']}: {v['failure_reason']}"


def test_lines(body):
    """A line per measured test of a fit: measured forces, those of the δF̂ optimum and, with the
    weighted fit, those of its optimum with the pulls (F − F_exp)/σ."""
    out = []
    for t in body.get("tests", []):
        line = (f"  {t['name'] or body['case_name']}: measured Fc = {t['Fc_exp']:.1f} ± "
                f"{t['Fc_uncertainty']:.1f}, Ft = {t['Ft_exp']:.1f} ± {t['Ft_uncertainty']:.1f} "
                f"N/mm; δF̂ optimum Fc = {t['Fc']:.1f}, Ft = {t['Ft']:.1f} (δFc = "
                f"{100 * t['err_Fc']:.1f} %, δFt = {100 * t['err_Ft']:.1f} %)")
        if "weighted_Fc" in t:
            line += (f"; weighted optimum Fc = {t['weighted_Fc']:.1f}, Ft = "
                     f"{t['weighted_Ft']:.1f} (pulls {t['pull_Fc']:+.1f}σ, {t['pull_Ft']:+.1f}σ)")
        out.append(line)
    return out


def prediction_lines(body):
    """What `sphcut predict` prints: the law, then a line per test."""
    out = [f"law: {body['law']['line']}"]
    for t in body["tests"]:
        head = f"  {t['name']} ({'fitted' if t['fitted'] else 'predicted'}, " \
               f"{t['speed_m_per_min']:g} m/min, edge {1000 * t['edge_radius_mm']:.1f} µm): "
        if "Fc" not in t:
            out.append(head + f"{t['status']}: {t['failure_reason']}")
            continue
        cells = []
        for k in ("Fc", "Ft"):
            cell = (f"{k} {t[k]:.1f} ± {t[k + '_sem']:.1f} against {t[k + '_N_per_mm']:.1f} ± "
                    f"{t.get(k + '_uncertainty_N_per_mm', 0.0):.1f} ({100 * t['dev_' + k]:+.1f} %")
            cell += f", {t['pull_' + k]:+.1f}σ)" if t["pull_" + k] is not None else ")"
            if body["band"]:
                lo, hi = t[k + "_band"]
                cell += f" band {lo:.1f}–{hi:.1f}"
            cells.append(cell)
        out.append(head + "; ".join(cells) + " N/mm")
    return out
