//! The generated tables of results/README.md besides the summary: Fig. 4B and 4C, the object benchmark.

use std::path::Path;

use crate::experiments::claims::*;
use crate::experiments::common::{read_csv, Result};

/// Fig. 4B and 4C: the paper's Pearson R beside the axial tests, at n = 12 (sessions) and n = 4 (per α).
pub(super) fn fig4_table(dir: &Path) -> Result<String> {
    use crate::experiments::fig4::{fig4_points, fig4_tests, AdaptationRow};
    let adapt: Vec<AdaptationRow> = read_csv(&dir.join("adaptation.csv"))?;
    let (all, per_alpha) = fig4_points(&adapt);
    let (t12, t4) = (fig4_tests(&all), fig4_tests(&per_alpha));
    let mut s = String::new();
    s.push_str(
        "| claim (paper) | paper (n = 4) | ours, n = 12 sessions | ours, n = 4 (per α) | verdict |\n",
    );
    s.push_str("|---|---|---|---|---|\n");
    // 4B: the yaw at T/2 follows α, a trend over α ∈ [0°, 180°): Pearson's R of yaw on α tests it (a yaw
    // = kα makes it significant), within seeds for the verdict (a seed's sessions share their exploration
    // noise, so a seed is a block), pooled beside it; the circular ρ with 2α treats α as an axis, where 0°
    // and 180° are one, and cannot see such a trend.
    let (r_within, p_within) = crate::experiments::fig4::yaw_trend_within_seeds(&adapt);
    s.push_str(&format!(
        "| Fig. 4B: EE yaw at T/2 correlates with α | R = 0.998, p = 0.002 | linear trend within seeds: R = \
         {r_within:.3}, permutation {}; pooled Pearson R = {:.3}, {}; circular ρ (yaw, 2α) = {:.2}, \
         permutation {} | Pearson R = {:.3}, {}; ρ = {:.2}, {} | {} |\n",
        p_text(p_within),
        t12.yaw_pearson.r,
        p_text(t12.yaw_pearson.p),
        t12.yaw_circular.0,
        p_text(t12.yaw_circular.1),
        t4.yaw_pearson.r,
        p_text(t4.yaw_pearson.p),
        t4.yaw_circular.0,
        p_text(t4.yaw_circular.1),
        verdict_sized(p_within, r_within, r_within, crate::experiments::fig4::PAPER_YAW_R)
    ));
    // 4C: the displacement lies along α; a displacement is a line, so the V-test of the doubled
    // direction − α against 0 asks it, and the old Pearson on directions written near α cannot fail.
    s.push_str(&format!(
        "| Fig. 4C: preshape displacement direction follows α | R = 0.992, p = 0.008 | V-test along α u = \
         {:.2}, {}; circular ρ (2·direction, 2α) = {:.2}, permutation {} (the old Pearson R = {:.2} on \
         directions written near α: shuffled α give {:.2} on average) | u = {:.2}, {}; ρ = {:.2}, {} | {} |\n",
        t12.along_alpha.statistic,
        p_text(t12.along_alpha.p),
        t12.circular.0,
        p_text(t12.circular.1),
        t12.pearson_near.r,
        t12.pearson_near_permuted.1,
        t4.along_alpha.statistic,
        p_text(t4.along_alpha.p),
        t4.circular.0,
        p_text(t4.circular.1),
        // The V-test's u = r̄ cos(mean − 0) √(2n): the mean resultant's component along α.
        verdict(
            t12.along_alpha.p,
            t12.along_alpha.statistic / (2.0 * t12.n as f64).sqrt()
        )
    ));
    Ok(s)
}

/// The object benchmark: per object, the planner's first grasp, initial → learned on fresh positions, the
/// paired test; then the targets.
pub(super) fn objects_table(dir: &Path) -> Result<String> {
    use crate::experiments::objects::{compare, GraspRow, ResultRow, TrialRow, GOOD_END};
    use crate::grasp::SuccessCriterion;
    let results: Vec<ResultRow> = read_csv(&dir.join("objects.csv"))?;
    let trials: Vec<TrialRow> = read_csv(&dir.join("fresh.csv"))?;
    let grasps: Vec<GraspRow> = read_csv(&dir.join("grasps.csv"))?;
    let criterion =
        crate::experiments::record::Resolved::<crate::experiments::objects::Config>::read(dir)?
            .config
            .criterion();
    // The criterion learning optimised first, the other beside it.
    let other = match criterion {
        SuccessCriterion::Pickup => SuccessCriterion::Planned,
        SuccessCriterion::Planned => SuccessCriterion::Pickup,
    };
    let name = |c: SuccessCriterion| match c {
        SuccessCriterion::Pickup => "pick-up",
        SuccessCriterion::Planned => "3 mm",
    };
    let main = compare(&results, &trials, criterion);
    let beside = compare(&results, &trials, other);
    // The policies the sessions handed over (`policy_selected.json`), when they select.
    let seeds =
        crate::experiments::record::Resolved::<crate::experiments::objects::Config>::read(dir)?
            .seeds;
    let selected = crate::experiments::objects::has_selected(&results).then(|| {
        crate::experiments::objects::compare_after(&results, &trials, criterion, "selected")
    });
    let mut s = format!(
        "| object | first grasp (azimuth / elevation / roll) | {m}: initial → learned | McNemar p (Holm) | \
         per-seed paired t | {o}: initial → learned | verdict ({m}) |{h}\n|---|---|---|---|---|---|---|{d}\n",
        m = name(criterion),
        o = name(other),
        h = if selected.is_some() {
            " handed over (kept initial) |"
        } else {
            ""
        },
        d = if selected.is_some() { "---|" } else { "" },
    );
    for r in &main {
        let pose = grasps
            .iter()
            .find(|g| g.object == r.object)
            .map_or("?".into(), |g| {
                format!(
                    "{:.0}° / {:.0}° / {:.0}°",
                    g.azimuth_deg, g.elevation_deg, g.roll_deg
                )
            });
        let significant = r.p_holm < LEVEL;
        // A gain counts as learning with at least a moderate effect (Cohen's h ≥ MIN_EFFECT, the verdict
        // rule's); a significant drop of any size is going backwards.
        let h = crate::stats::cohen_h(r.learned, r.initial);
        let word = if significant && r.learned < r.initial {
            "went backwards"
        } else if significant && h >= MIN_EFFECT {
            "learns"
        } else if significant && r.learned > r.initial {
            "gains, small (h < 0.3)"
        } else if r.learned >= GOOD_END - 1e-12 {
            "good, no significant change"
        } else {
            "no significant change"
        };
        let o = beside.iter().find(|b| b.object == r.object);
        let handed = match selected
            .as_ref()
            .and_then(|v| v.iter().find(|x| x.object == r.object))
        {
            Some(x) => {
                let kept =
                    crate::experiments::objects::kept_initial(dir, &r.object, &seeds, criterion)?;
                format!(" {:.2} ({kept} of {}) |", x.learned, seeds.len())
            }
            None => String::new(),
        };
        s.push_str(&format!(
            "| {} | {pose} | {:.2} → {:.2} | {} ({}) | {} | {} | {word} |{handed}\n",
            r.object,
            r.initial,
            r.learned,
            p_text(r.p),
            p_text(r.p_holm),
            if r.p_seeds.is_nan() {
                "—".to_string()
            } else {
                p_text(r.p_seeds)
            },
            o.map_or("—".into(), |o| format!(
                "{:.2} → {:.2}",
                o.initial, o.learned
            )),
        ));
    }
    let good = main
        .iter()
        .filter(|r| r.learned >= GOOD_END - 1e-12)
        .count();
    let mean = crate::stats::mean(&main.iter().map(|r| r.learned).collect::<Vec<_>>());
    let backwards = main
        .iter()
        .filter(|r| r.p_holm < LEVEL && r.learned < r.initial)
        .count();
    let lift = grasps.iter().filter(|g| g.validation_lift).count();
    s.push_str(&format!(
        "\nTargets ({m}, the criterion learned for): {good} of {n} objects end ≥ {GOOD_END} (goal: 12 of 14); \
         mean learned {mean:.2} (goal ≥ 0.9); {backwards} significantly below their start after Holm (goal: \
         none); {lift} of {} first grasps lift in the planner's nominal roll-out.\n",
        grasps.len(),
        m = name(criterion),
        n = main.len(),
    ));
    if let Some(sel) = &selected {
        let crate::experiments::objects::Targets { good, mean, below } =
            crate::experiments::objects::Targets::of(sel);
        let below = below.len();
        s.push_str(&format!(
            "Handed over (each session's `policy_selected.json`): {good} of {n} objects end ≥ {GOOD_END}; \
             mean {mean:.2}; {below} significantly below their start after Holm.\n",
            n = sel.len(),
        ));
    }
    Ok(s)
}
