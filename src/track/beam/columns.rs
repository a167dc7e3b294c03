//! One-step responses to unit loads along a varying section (a turnout's transfer rail),
//! solved once per factorisation and kept: the window's matrices change only when it moves by
//! a bay (every few tens of steps), and a wheel's load moves across an element in several
//! steps, so most steps find every loaded degree of freedom's response already solved. Each
//! is cut below 1e-12 of its peak, as the periodic responses of a uniform rail are
//! ([`super::LoadResponses`]): the sum of them equals a solve to that cut.
//!
//! When the window moves on by whole bays the matrices are the old ones moved, but at the
//! ends (the absorbing zones move with the window, the bays ahead are new): a kept response
//! whose entries lie clear of both ends before and after the move is the new factorisation's
//! response to the same station's load, to its cut, and is kept, re-indexed. Only the
//! responses near the ends (none under the wheels, 15 m in) are solved again.

use std::collections::HashMap;

use super::BeamLayer;

/// The kept responses of one factorisation: for a DOF, the offset of the first kept entry and
/// the entries.
#[derive(Clone, Debug, Default)]
pub(super) struct ColumnCache {
    /// The factorisation generation they belong to.
    generation: u64,
    columns: HashMap<usize, (usize, Vec<f64>)>,
    /// Degrees of freedom the window moved by since the columns were solved, and how many at
    /// each end changed with it.
    moved: Option<(usize, usize)>,
    /// Responses solved so far (for statistics).
    solved: u64,
}

/// A [`ColumnCache`] the contact of several wheelsets, evaluated on several threads, may fill
/// at once (a clone copies the kept columns).
#[derive(Debug, Default)]
pub(super) struct SharedColumns(std::sync::Mutex<ColumnCache>);

impl Clone for SharedColumns {
    fn clone(&self) -> Self {
        Self(std::sync::Mutex::new(self.lock().clone()))
    }
}

impl SharedColumns {
    /// The cache (a panic while it was held left it consistent: it is only ever extended).
    pub(super) fn lock(&self) -> std::sync::MutexGuard<'_, ColumnCache> {
        self.0
            .lock()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }

    /// The cache, from a unique borrow.
    pub(super) fn get_mut(&mut self) -> &mut ColumnCache {
        self.0
            .get_mut()
            .unwrap_or_else(std::sync::PoisonError::into_inner)
    }
}

impl ColumnCache {
    /// The window moved on by `dofs` degrees of freedom; `ends` at each end of it changed.
    pub(super) fn window_moved(&mut self, dofs: usize, ends: usize) {
        let (s, e) = self.moved.unwrap_or((0, 0));
        self.moved = Some((s + dofs, e.max(ends)));
    }

    /// For a new factorisation: the columns clear of the changed ends kept, re-indexed by the
    /// window's move (all dropped if it did not move: a new time step). `n` degrees of freedom.
    fn renew(&mut self, generation: u64, n: usize) {
        self.generation = generation;
        match self.moved.take() {
            Some((s, ends)) if s > 0 => {
                let old = std::mem::take(&mut self.columns);
                self.columns = old
                    .into_iter()
                    .filter(|(_, (start, vals))| {
                        *start >= s + ends && start + vals.len() + ends <= n
                    })
                    .map(|(dof, (start, vals))| (dof - s, (start - s, vals)))
                    .collect();
            }
            _ => self.columns.clear(),
        }
    }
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
        let mut guard = self.column_cache.lock();
        let cache = &mut *guard;
        if cache.generation != self.generation {
            cache.renew(self.generation, self.n);
        }
        let solved = &mut cache.solved;
        let (start, vals) = cache.columns.entry(dof).or_insert_with(|| {
            *solved += 1;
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

#[cfg(test)]
mod tests {
    use super::super::{BeamLayer, Foundation, Link, Section, SectionTable};

    fn layer() -> BeamLayer {
        let sec = |ei: f64| Section {
            ei_n_m2: ei,
            mass_per_m_kg: 60.21,
        };
        // a section stiffening along the track, as a switch blade's joined rails do
        let table = SectionTable {
            x_m: vec![-50.0, 150.0],
            sections: vec![sec(6.4e6), sec(1.9e7)],
        };
        let foundation = Foundation::Discrete(vec![
            Link {
                stiffness_n_per_m: 6.5e7,
                damping_n_s_per_m: 7.5e4,
                mass_kg: 125.5,
            },
            Link {
                stiffness_n_per_m: 1.3775e8,
                damping_n_s_per_m: 5.88e4,
                mass_kg: 0.0,
            },
        ]);
        BeamLayer::new(0.6, 3, 60, -18.0, sec(6.4e6), Some(table), foundation)
    }

    /// Responses kept across the window's moves (re-indexed) give the motion of responses
    /// solved afresh after every move, and most of them are not solved again.
    #[test]
    fn responses_kept_across_moves_equal_fresh_ones() {
        let (mut kept, mut fresh) = (layer(), layer());
        let (dt, v) = (2.5e-4, 60.0);
        let mut moves = 0;
        for step in 0..1200 {
            let x = -3.0 + v * dt * step as f64;
            for l in [&mut kept, &mut fresh] {
                // the window follows the load: centred on it, moved by whole bays
                let mid = l.start_m + 0.5 * 60.0 * 0.6;
                let bays = ((x - mid) / 0.6).floor();
                if bays >= 1.0 {
                    l.shift(bays as usize);
                }
                l.predict(dt);
                l.add_force(x, -1e5);
                l.add_force(x - 2.5, -1e5);
            }
            if fresh.column_cache.get_mut().moved.is_some() {
                moves += 1;
                fresh.column_cache.get_mut().moved = None;
            }
            kept.step(dt);
            fresh.step(dt);
        }
        let (a, b) = (kept.node_displacements(), fresh.node_displacements());
        let peak = a.iter().fold(0.0f64, |m, (_, w)| m.max(w.abs()));
        let worst = a
            .iter()
            .zip(&b)
            .fold(0.0f64, |m, ((_, p), (_, q))| m.max((p - q).abs()));
        let (ka, kb) = (
            kept.column_cache.get_mut().solved,
            fresh.column_cache.get_mut().solved,
        );
        assert!(moves > 20, "the window moved {moves} times");
        assert!(2 * ka < kb, "{ka} responses solved, {kb} afresh");
        assert!(peak > 1e-4 && worst < 1e-10 * peak, "{worst} of {peak}");
        println!("{moves} moves: largest difference {worst:.2e} m of {peak:.2e}; {ka} responses solved, {kb} afresh");
    }
}
