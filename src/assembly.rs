//! Sparse assembly into faer matrices: the sparsity pattern is built once from the
//! elements' scatters, and every later assembly refills the values in place.

use crate::elements::{beam, cable};
use crate::model::{Model, Scatter};
use faer::sparse::{SparseColMat, Triplet};
use nalgebra::DMatrix;

/// A square sparse matrix over the model's equations.
pub type SparseMatrix = SparseColMat<usize, f64>;

/// The internal forces and tangent stiffness of the structure at one state.
#[derive(Debug, Clone)]
pub struct StructuralState {
    /// Internal force vector (gradient of the strain energy), N.
    pub force: Vec<f64>,
    /// Tangent stiffness K_T (material plus initial-stress parts).
    pub tangent: SparseMatrix,
    /// Axial force of each beam element, N.
    pub beam_axial: Vec<f64>,
    /// Internal force vector of each beam element in its local axes (its end forces).
    pub beam_local_force: Vec<beam::Vec12>,
    /// Axial force of each cable element, N.
    pub cable_axial: Vec<f64>,
}

/// The pattern and the value slots of every element, built once per model.
#[derive(Debug, Clone)]
pub struct Assembler {
    template: SparseMatrix,
    beam_slots: Vec<Vec<usize>>,
    cable_slots: Vec<Vec<usize>>,
}

fn slots(template: &SparseMatrix, s: &Scatter) -> Vec<usize> {
    let col_ptr = template.symbolic().col_ptr();
    let row_idx = template.symbolic().row_idx();
    let mut out = Vec::with_capacity(s.equations.len() * s.equations.len());
    for &col in &s.equations {
        let rows = &row_idx[col_ptr[col]..col_ptr[col + 1]];
        for &row in &s.equations {
            // The pattern holds every (row, col) of the element, so the search succeeds.
            let k = rows.binary_search(&row).unwrap_or(0);
            out.push(col_ptr[col] + k);
        }
    }
    out
}

/// Adds `mapᵀ k map` into the values at `slots` (column-major over the scatter's
/// equations); `k` is the element matrix, column-major. Where every element dof maps to at
/// most one equation with coefficient 1 (no rigid arm), the entries are added directly.
fn scatter_add(values: &mut [f64], slots: &[usize], s: &Scatter, k: &[f64]) {
    let n = s.equations.len();
    let rows = s.map.nrows();
    if let Some(select) = &s.selection {
        for (b, cb) in select.iter().enumerate() {
            let Some(cb) = cb else { continue };
            for (a, ca) in select.iter().enumerate() {
                if let Some(ca) = ca {
                    values[slots[cb * n + ca]] += k[b * rows + a];
                }
            }
        }
        return;
    }
    let k = DMatrix::from_column_slice(rows, rows, k);
    let reduced = s.map.transpose() * k * &s.map;
    for c in 0..n {
        for r in 0..n {
            values[slots[c * n + r]] += reduced[(r, c)];
        }
    }
}

fn scatter_force(force: &mut [f64], s: &Scatter, f: &[f64]) {
    for (j, &eq) in s.equations.iter().enumerate() {
        force[eq] += (0..f.len()).map(|i| s.map[(i, j)] * f[i]).sum::<f64>();
    }
}

impl Assembler {
    /// Builds the sparsity pattern of the model's matrices.
    pub fn new(model: &Model) -> Self {
        let n = model.n_equations;
        let mut triplets = Vec::new();
        for s in model.beam_scatter.iter().chain(&model.cable_scatter) {
            for &c in &s.equations {
                for &r in &s.equations {
                    triplets.push(Triplet::new(r, c, 0.0));
                }
            }
        }
        // Diagonal always present, so that a dof without stiffness shows as singular.
        triplets.extend((0..n).map(|i| Triplet::new(i, i, 0.0)));
        let template = SparseMatrix::try_new_from_triplets(n, n, &triplets).unwrap_or_else(|_| {
            SparseMatrix::try_new_from_triplets(n, n, &[]).unwrap_or_else(|_| unreachable!())
        });
        let beam_slots = model
            .beam_scatter
            .iter()
            .map(|s| slots(&template, s))
            .collect();
        let cable_slots = model
            .cable_scatter
            .iter()
            .map(|s| slots(&template, s))
            .collect();
        Self {
            template,
            beam_slots,
            cable_slots,
        }
    }

    /// A zero matrix with the model's pattern.
    pub fn zeros(&self) -> SparseMatrix {
        let mut m = self.template.clone();
        m.val_mut().fill(0.0);
        m
    }

    /// The consistent mass matrix of the structure (girder, ribs, struts, hangers).
    pub fn mass(&self, model: &Model) -> SparseMatrix {
        let mut m = self.zeros();
        let values = m.val_mut();
        for (e, el) in model.beams.iter().enumerate() {
            let t = beam::transformation(&el.rotation);
            let local = beam::mass(&el.section, el.length);
            let global = t.transpose() * local * t;
            scatter_add(
                values,
                &self.beam_slots[e],
                &model.beam_scatter[e],
                global.as_slice(),
            );
        }
        for (e, el) in model.cables.iter().enumerate() {
            let local = cable::mass(&el.section, el.chord.norm());
            scatter_add(
                values,
                &self.cable_slots[e],
                &model.cable_scatter[e],
                local.as_slice(),
            );
        }
        m
    }

    /// Internal forces and tangent stiffness at the equation vector `q`, with the initial
    /// stress `prestress[h]` (Pa) in every cable element of hanger `h`.
    pub fn state(&self, model: &Model, q: &[f64], prestress: &[f64]) -> StructuralState {
        self.evaluate(model, q, prestress, true)
    }

    /// Internal forces and member forces only; the tangent is left at zero.
    pub fn forces(&self, model: &Model, q: &[f64], prestress: &[f64]) -> StructuralState {
        self.evaluate(model, q, prestress, false)
    }

    fn evaluate(
        &self,
        model: &Model,
        q: &[f64],
        prestress: &[f64],
        with_tangent: bool,
    ) -> StructuralState {
        let mut tangent = self.zeros();
        let mut force = vec![0.0; model.n_equations];
        let mut beam_axial = Vec::with_capacity(model.beams.len());
        let mut beam_local_force = Vec::with_capacity(model.beams.len());
        let mut cable_axial = Vec::with_capacity(model.cables.len());
        let values = tangent.val_mut();
        for (e, el) in model.beams.iter().enumerate() {
            let t = beam::transformation(&el.rotation);
            let local = t * model.beam_global_displacements(e, q);
            let r = beam::response(&el.section, el.length, &local);
            if with_tangent {
                let k = t.transpose() * r.tangent * t;
                scatter_add(
                    values,
                    &self.beam_slots[e],
                    &model.beam_scatter[e],
                    k.as_slice(),
                );
            }
            let f = t.transpose() * r.force;
            scatter_force(&mut force, &model.beam_scatter[e], f.as_slice());
            beam_axial.push(r.axial_force);
            beam_local_force.push(r.force);
        }
        for (e, el) in model.cables.iter().enumerate() {
            let u = model.cable_displacements(e, q);
            let r = cable::response(&el.section, &el.chord, prestress[el.hanger], &u);
            if with_tangent {
                scatter_add(
                    values,
                    &self.cable_slots[e],
                    &model.cable_scatter[e],
                    r.tangent.as_slice(),
                );
            }
            scatter_force(&mut force, &model.cable_scatter[e], r.force.as_slice());
            cable_axial.push(r.axial_force);
        }
        StructuralState {
            force,
            tangent,
            beam_axial,
            beam_local_force,
            cable_axial,
        }
    }

    /// ∂(internal force)/∂S0_h for every hanger h at state `q`: one column per hanger.
    pub fn prestress_sensitivity(
        &self,
        model: &Model,
        q: &[f64],
        prestress: &[f64],
    ) -> Vec<Vec<f64>> {
        let mut cols = vec![vec![0.0; model.n_equations]; model.hangers.len()];
        for (e, el) in model.cables.iter().enumerate() {
            let u = model.cable_displacements(e, q);
            let r = cable::response(&el.section, &el.chord, prestress[el.hanger], &u);
            scatter_force(
                &mut cols[el.hanger],
                &model.cable_scatter[e],
                r.force_per_prestress.as_slice(),
            );
        }
        cols
    }

    /// The dead-load vector (work-equivalent nodal loads of the distributed dead loads).
    pub fn dead_load(&self, model: &Model) -> Vec<f64> {
        let mut f = vec![0.0; model.n_equations];
        for d in &model.dead_loads {
            let el = &model.beams[d.element];
            let p = el.rotation * d.per_metre;
            let local = beam::distributed_load(el.length, [p.x, p.y, p.z, 0.0], 0.0, 1.0);
            let global = beam::transformation(&el.rotation).transpose() * local;
            scatter_force(&mut f, &model.beam_scatter[d.element], global.as_slice());
        }
        f
    }

    /// Adds a beam element's matrix, given in its local axes, into the values of a matrix
    /// with the model's pattern (scaled by `factor`).
    pub fn add_beam_local_matrix(
        &self,
        model: &Model,
        values: &mut [f64],
        element: usize,
        local: &beam::Mat12,
        factor: f64,
    ) {
        let t = beam::transformation(&model.beams[element].rotation);
        let global = factor * (t.transpose() * local * t);
        scatter_add(
            values,
            &self.beam_slots[element],
            &model.beam_scatter[element],
            global.as_slice(),
        );
    }

    /// Adds a beam element's global load vector (12 dofs) into `f`.
    pub fn add_beam_load(model: &Model, element: usize, global: &[f64], f: &mut [f64]) {
        scatter_force(f, &model.beam_scatter[element], global);
    }
}
