//! `tiedarch modal`, `static` and `keys`: the bridge's modes, its dead-load state and the
//! scenario keys.

use super::{ScenarioArgs, load, out, out_raw, print_json};
use clap::Args;
use serde::Serialize;
use tiedarch::analyses::modal::{self, Mode};
use tiedarch::analyses::static_live;
use tiedarch::error::Error;
use tiedarch::scenario::keys;

#[derive(Args)]
pub struct ModalArgs {
    #[command(flatten)]
    scenario: ScenarioArgs,
    /// Number of modes.
    #[arg(long, default_value_t = 12, value_parser = clap::value_parser!(u32).range(1..=200))]
    modes: u32,
}

#[derive(Serialize)]
struct ModalReport<'a> {
    scenario: &'a str,
    dofs: usize,
    modes: &'a [Mode],
}

/// The lowest prestressed modes, as a table or JSON.
pub fn modal(args: &ModalArgs) -> Result<(), Error> {
    let bridge = load(&args.scenario)?;
    let found = modal::modes(&bridge, args.modes as usize)?;
    if args.scenario.json {
        print_json(&ModalReport {
            scenario: &bridge.scenario.name,
            dofs: bridge.model.n_equations,
            modes: &found,
        });
        return Ok(());
    }
    out!(
        "{}: {} equations, prestressed modes",
        bridge.scenario.name,
        bridge.model.n_equations
    );
    out!("{:>4}  {:>10}  {:>9}  class", "mode", "f [Hz]", "T [s]");
    for m in &found {
        out!(
            "{:>4}  {:>10.4}  {:>9.4}  {}",
            m.index,
            m.frequency_hz,
            m.period_s,
            m.class.name()
        );
    }
    Ok(())
}

/// The dead-load zero configuration and the strip's quasi-static increment.
pub fn static_state(scenario: &ScenarioArgs) -> Result<(), Error> {
    let mut bridge = load(scenario)?;
    let report = static_live::report(&mut bridge)?;
    if scenario.json {
        print_json(&report);
        return Ok(());
    }
    out!(
        "{}: {} equations, dead-load zero configuration",
        report.scenario,
        report.dofs
    );
    out!(
        "post-tensioning Newton iterations {}, largest anchor |U3| {:.3e} m",
        report.newton_iterations,
        report.max_anchor_residual_m
    );
    let m = bridge.model.hangers.len() / 2;
    out!(
        "{:>7}  {:>8}  {:>14}  {:>14}",
        "hanger",
        "X1 [m]",
        "N(-B/2) [kN]",
        "N(+B/2) [kN]"
    );
    for i in 0..m {
        out!(
            "{:>7}  {:>8.2}  {:>14.1}  {:>14.1}",
            i + 1,
            bridge.model.hangers[i].x1,
            report.hanger_forces_n[i] / 1e3,
            report.hanger_forces_n[m + i] / 1e3
        );
    }
    out!(
        "girder axial force at midspan (tie): {:.1} kN",
        report.girder_axial_midspan_n / 1e3
    );
    out!(
        "rib axial force at the crown:        {:.1} kN",
        report.arch_axial_crown_n / 1e3
    );
    let l = &report.live;
    out!("live strip p over the whole span, quasi-static increment:");
    out!("  girder U3 at X1/L = 0.50: {:.4} m", l.girder_u3_050);
    out!("  girder U3 at X1/L = 0.75: {:.4} m", l.girder_u3_075);
    out!("  arch crown U3:            {:.4} m", l.arch_u3_crown_m);
    out!(
        "  largest hanger ΔN:        {:.1} kN",
        l.hanger_dn_max_n / 1e3
    );
    out!(
        "  largest girder |ΔM2|:     {:.1} kN m",
        l.girder_m2_max_nm / 1e3
    );
    Ok(())
}

/// The scenario keys, as text or a Markdown table.
pub fn keys(markdown: bool) {
    if markdown {
        out_raw!("{}", keys::markdown_table());
        return;
    }
    for k in keys::KEYS {
        out!(
            "{:<32} {:<10} {} [{}; default {}]",
            k.key,
            k.unit,
            k.meaning,
            keys::allowed(k),
            k.default
        );
    }
}
