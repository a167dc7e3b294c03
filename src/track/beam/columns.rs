//! One-step responses to unit loads along a varying section (a turnout's transfer rail),
//! solved once per factorisation and kept: the window's matrices change only when it moves by
//! a bay (every few tens of steps), and a wheel's load moves across an element in several
//! steps, so most steps find every loaded degree of freedom's response already solved. Each
//! is cut below 1e-12 of its peak, as the periodic responses of a uniform rail are
//! ([`super::LoadResponses`]): the sum of them equals a solve to that cut.

use std::collections::HashMap;

use super::BeamLayer;

/// The kept responses of one factorisation: for a DOF, the offset of the first kept entry and
/// the entries.
#[derive(Clone, Debug, Default)]
pub(super) struct ColumnCache {
    /// The factorisation generation they belong to.
    generation: u64,
    columns: HashMap<usize, (usize, Vec<f64>)>,
}

impl BeamLayer {
    /// Calls `f(start, entries)` with the cut response to a unit load at `dof`, solving and
    /// keeping it if this factorisation has not seen it. None without a factorisation.
    pub(super) fn with_column<R>(
        &self,
        dof: usize,
        f: impl FnOnce(usize, &[f64]) -> R,
    ) -> Option<R> {
        let eff = self.eff.as_ref()?;
        let mut cache = self.column_cache.borrow_mut();
        if cache.generation != self.generation {
            cache.columns.clear();
            cache.generation = self.generation;
        }
        let (start, vals) = cache.columns.entry(dof).or_insert_with(|| {
            let mut x = vec![0.0; self.n];
            x[dof] = 1.0;
            eff.solve(&mut x);
            let peak = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let keep = |v: &f64| v.abs() > 1e-12 * peak;
            match (x.iter().position(keep), x.iter().rposition(keep)) {
                (Some(lo), Some(hi)) => (lo, x[lo..=hi].to_vec()),
                _ => (dof, Vec::new()),
            }
        });
        Some(f(*start, vals))
    }

    /// Adds `scale` times the response to the loads to `a_free` from the kept columns (used
    /// where the window has no periodic responses). False without a factorisation.
    pub(super) fn column_response(&mut self, scale: f64) -> bool {
        if self.eff.is_none() {
            return false;
        }
        let loaded = std::mem::take(&mut self.loaded);
        let mut a_free = std::mem::take(&mut self.a_free);
        for &i in &loaded {
            let fi = self.f[i] * scale;
            if fi == 0.0 {
                continue;
            }
            self.with_column(i, |start, vals| {
                for (o, v) in a_free[start..start + vals.len()].iter_mut().zip(vals) {
                    *o += fi * v;
                }
            });
        }
        self.a_free = a_free;
        self.loaded = loaded;
        true
    }
}
