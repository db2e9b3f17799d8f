//! The prestressed dead-load state that every later analysis starts from: the model, its
//! assembler and mass matrix, and the zero configuration (paper Section 2.1).

use super::responses::{Probes, Sample};
use super::zero_configuration::{self, ZeroConfiguration};
use crate::assembly::{Assembler, SparseMatrix};
use crate::error::{InputError, Result};
use crate::model::Model;
use crate::numerics::linear::LinearSolver;
use crate::scenario::derived::TiedArchProperties;
use crate::scenario::{Scenario, StructureKind};

/// The most equations a model may have: 12 times paper-300's default mesh (4073). Its dead
/// state and modes take 0.3 s at 5 000 equations (release, 2-core machine) and more than two
/// minutes at the key table's largest counts (99 hangers, 64 girder, 64 rib and 64 strut
/// elements per panel, 128 per hanger), so larger meshes are refused before anything is solved.
pub const MAX_EQUATIONS: usize = 50_000;

/// A built, prestressed bridge.
#[derive(Debug)]
pub struct PrestressedBridge {
    /// The scenario it was built from.
    pub scenario: Scenario,
    /// Derived properties (tied-arch scenarios only).
    pub properties: Option<TiedArchProperties>,
    /// The model.
    pub model: Model,
    /// Its sparse assembler.
    pub assembler: Assembler,
    /// Consistent mass matrix of the structure.
    pub mass: SparseMatrix,
    /// Dead-load vector.
    pub dead_load: Vec<f64>,
    /// The zero configuration.
    pub dead: ZeroConfiguration,
    /// The linear solver (its symbolic factorisation is reused).
    pub solver: LinearSolver,
    /// What the recorded responses read, about the dead-load state.
    pub probes: Probes,
}

impl PrestressedBridge {
    /// Builds the model and finds the dead-load zero configuration, and refuses it where it
    /// is not a stable equilibrium ([`zero_configuration::check_stable`]: a hanger in
    /// compression, or K_T0 not positive definite), naming the variant: every later
    /// analysis (modes, live increments, passages) starts from this state.
    pub fn new(scenario: &Scenario) -> Result<Self> {
        let bridge = Self::equilibrium(scenario)?;
        zero_configuration::check_stable(&bridge.model, &bridge.dead, &bridge.variant_name())?;
        Ok(bridge)
    }

    /// The dead-load state of the scenario in words, with the parameters that make a
    /// variant: e.g. "the dead-load zero configuration of paper-300 (m = 19, εF = 0.15, εA =
    /// 1.5)".
    pub fn variant_name(&self) -> String {
        let s = &self.scenario;
        match s.kind {
            StructureKind::TiedArch => format!(
                "the dead-load zero configuration of {} (m = {}, εF = {}, εA = {})",
                s.name, s.bridge.hangers, s.bridge.eps_f, s.bridge.eps_a
            ),
            _ => format!("the dead-load state of {}", s.name),
        }
    }

    /// Builds the model and finds the dead-load zero configuration without asking whether it
    /// is stable: for checks of equilibrium alone (an unstable equilibrium is still an
    /// equilibrium). No dynamic or incremental analysis may start from it.
    pub fn equilibrium(scenario: &Scenario) -> Result<Self> {
        let model = Model::build(scenario);
        if model.n_equations > MAX_EQUATIONS {
            let keys = match scenario.kind {
                StructureKind::TiedArch => {
                    "bridge.hangers, mesh.girder_per_panel, mesh.arch_per_panel, mesh.hanger_elements, mesh.strut_elements"
                }
                StructureKind::Beam => "beam.elements",
            };
            return Err(InputError::invalid(
                keys,
                format!("a model of {} equations", model.n_equations),
                format!(
                    "counts giving at most {MAX_EQUATIONS} equations (paper-300's default mesh has 4073)"
                ),
            )
            .into());
        }
        let assembler = Assembler::new(&model);
        let mass = assembler.mass(&model);
        let dead_load = assembler.dead_load(&model);
        let properties = (scenario.kind == StructureKind::TiedArch)
            .then(|| TiedArchProperties::from_scenario(scenario));
        // Trial post-tensioning: g^G Δ / 2 per hanger (spec), as a stress.
        let trial = properties.as_ref().map_or(0.0, |p| {
            p.girder_dead_load * p.hanger_step / 2.0 / p.hanger_area
        });
        let mut solver = LinearSolver::new();
        let dead = zero_configuration::solve(&model, &assembler, &mut solver, &dead_load, trial)?;
        let probes = Probes::new(&model, &dead.solution.q);
        Ok(Self {
            scenario: scenario.clone(),
            properties,
            model,
            assembler,
            mass,
            dead_load,
            dead,
            solver,
            probes,
        })
    }

    /// The out-of-balance force left in the dead-load state, F_dead − f_int(q_dead) (at the
    /// static tolerance). Later analyses subtract it, so that they measure their own
    /// residuals about an exact equilibrium.
    pub fn dead_residual(&self) -> Vec<f64> {
        self.dead_load
            .iter()
            .zip(&self.dead.solution.state.force)
            .map(|(f, g)| f - g)
            .collect()
    }

    /// The tangent stiffness of the prestressed dead-load state.
    pub fn tangent(&self) -> &SparseMatrix {
        &self.dead.solution.state.tangent
    }

    /// Measures the responses at the live displacement `u` and acceleration `a` (relative to
    /// the dead-load state).
    pub fn measure(&self, u: &[f64], a: &[f64], time: f64, front: f64) -> Sample {
        let probes = &self.probes;
        probes.sample(
            &self.model,
            &self.dead,
            &Probes::read(&probes.displacement, u),
            &Probes::read(&probes.acceleration, a),
            time,
            front,
        )
    }
}
