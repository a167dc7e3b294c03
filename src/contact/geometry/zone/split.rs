//! The split of one interpenetration zone with several minima into one part per minimum
//! (see the [module documentation](super)): above each saddle a side is its own minimum's, the
//! band below is shared in proportion to each side's reach above the saddle.

use smallvec::SmallVec;

use crate::contact::geometry::MAX_PATCHES;

/// Minima of one zone and the saddles between them.
#[derive(Clone, Debug, PartialEq)]
pub(super) struct Zone {
    /// Wheel profile coordinate and vertical interpenetration −g of each minimum.
    pub(super) minima: SmallVec<[(f64, f64); MAX_PATCHES]>,
    /// Wheel profile coordinate and vertical interpenetration of the saddle after each minimum
    /// but the last.
    pub(super) saddles: SmallVec<[(f64, f64); MAX_PATCHES]>,
}

impl Zone {
    /// The saddle that splits minima `i0..=i1` first as the level rises (the shallowest).
    pub(super) fn split_at(&self, i0: usize, i1: usize) -> usize {
        (i0..i1)
            .min_by(|&a, &b| self.saddles[a].1.total_cmp(&self.saddles[b].1))
            .unwrap_or(i0)
    }

    /// Share of the left side (minima `i0..=j`) in the band below saddle `j`.
    pub(super) fn left_share(&self, i0: usize, j: usize, i1: usize) -> f64 {
        let level = self.saddles[j].1;
        let peak = |r: std::ops::RangeInclusive<usize>| {
            r.map(|i| self.minima[i].1).fold(level, f64::max) - level
        };
        let (l, r) = (peak(i0..=j), peak(j + 1..=i1));
        if l + r > 0.0 {
            l / (l + r)
        } else {
            0.5
        }
    }

    /// Adds `amount` to minima `i0..=i1` in their shares.
    pub(super) fn distribute(&self, amount: f64, i0: usize, i1: usize, out: &mut [f64]) {
        if i0 == i1 {
            out[i0] += amount;
            return;
        }
        let j = self.split_at(i0, i1);
        let w = self.left_share(i0, j, i1);
        self.distribute(amount * w, i0, j, out);
        self.distribute(amount * (1.0 - w), j + 1, i1, out);
    }

    /// Splits the vertical interpenetration `e` at wheel coordinate `s` among minima `i0..=i1`
    /// above `floor` (see the module documentation), the zone's levels all raised by `shift`.
    #[allow(clippy::too_many_arguments)]
    pub(super) fn split(
        &self,
        e: f64,
        s: f64,
        i0: usize,
        i1: usize,
        floor: f64,
        shift: f64,
        out: &mut [f64],
    ) {
        if e <= floor {
            return;
        }
        if i0 == i1 {
            out[i0] += e - floor;
            return;
        }
        let j = self.split_at(i0, i1);
        let level = (self.saddles[j].1 + shift).max(floor);
        let band = (e - floor).min(level - floor);
        let w = self.left_share(i0, j, i1);
        self.distribute(band * w, i0, j, out);
        self.distribute(band * (1.0 - w), j + 1, i1, out);
        if s < self.saddles[j].0 {
            self.split(e, s, i0, j, level, shift, out);
        } else {
            self.split(e, s, j + 1, i1, level, shift, out);
        }
    }
}

/// [`Zone::split`] of a zone raised by a shift, in closed form for one or two minima (nearly
/// always); a negative interpenetration (a node of a shifted zone beyond its new edge) is
/// carried on linearly in the band below the saddles.
pub(super) struct Splitter<'a> {
    zone: &'a Zone,
    shift: f64,
    /// Two minima: the saddle's place and level, and the left minimum's share of the band.
    two: Option<(f64, f64, f64)>,
}

impl Zone {
    pub(super) fn splitter(&self, shift: f64) -> Splitter<'_> {
        let two = (self.minima.len() == 2).then(|| {
            let (t, level) = (self.saddles[0].0, (self.saddles[0].1 + shift).max(0.0));
            (t, level, self.left_share(0, 0, 1))
        });
        Splitter {
            zone: self,
            shift,
            two,
        }
    }
}

impl Splitter<'_> {
    /// The parts of the interpenetration `e` at `s` (written over `parts`).
    pub(super) fn parts(&self, e: f64, s: f64, parts: &mut [f64; MAX_PATCHES]) {
        let n = self.zone.minima.len();
        match (n, self.two) {
            (1, _) => parts[0] = e,
            (2, Some((t, level, w))) => {
                let band = e.min(level);
                let top = (e - level).max(0.0);
                let (l, r) = if s < t { (top, 0.0) } else { (0.0, top) };
                parts[0] = band * w + l;
                parts[1] = band * (1.0 - w) + r;
            }
            _ => {
                parts.fill(0.0);
                if e < 0.0 {
                    self.zone.distribute(e, 0, n - 1, parts);
                } else {
                    self.zone.split(e, s, 0, n - 1, 0.0, self.shift, parts);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Zone;
    use smallvec::smallvec;

    /// The parts of interpenetration `e` at `s` (two minima).
    fn parts(zone: &Zone, e: f64, s: f64) -> [f64; 4] {
        let mut out = [0.0; 4];
        zone.split(e, s, 0, zone.minima.len() - 1, 0.0, 0.0, &mut out);
        out
    }

    fn two(e1: f64, e2: f64, saddle: f64) -> Zone {
        Zone {
            minima: smallvec![(-1.0, e1), (1.0, e2)],
            saddles: smallvec![(0.0, saddle)],
        }
    }

    #[test]
    fn parts_add_up_and_stay_continuous() {
        // every split adds up to the interpenetration, on both sides of the saddle
        for zone in [two(10.0, 6.0, 4.0), two(3.0, 9.0, 2.5), two(5.0, 5.0, 1.0)] {
            for (e, s) in [(0.5, -0.5), (3.0, 0.7), (8.0, -1.2), (0.0, 0.1)] {
                let p = parts(&zone, e, s);
                assert!((p.iter().sum::<f64>() - e).abs() < 1e-12, "{p:?} vs {e}");
                assert!(p.iter().all(|&x| x >= 0.0));
            }
        }
        // a minimum born at the saddle gets nothing
        let born = two(10.0, 4.0, 4.0);
        for (e, s) in [(2.0, -0.5), (4.0, 0.5), (9.0, -0.9)] {
            assert_eq!(parts(&born, e, s)[1], 0.0);
        }
        // zones that just join (saddle at zero) keep their own interpenetration
        let joined = two(10.0, 6.0, 0.0);
        assert_eq!(parts(&joined, 5.0, -0.5), [5.0, 0.0, 0.0, 0.0]);
        assert_eq!(parts(&joined, 5.0, 0.5), [0.0, 5.0, 0.0, 0.0]);
        // the deeper minimum changing: at equal depths the band is shared equally, and the
        // parts change continuously through it
        let (a, b) = (two(6.0 + 1e-9, 6.0, 2.0), two(6.0, 6.0 + 1e-9, 2.0));
        for (e, s) in [(1.0, -0.5), (5.0, 0.5)] {
            let (pa, pb) = (parts(&a, e, s), parts(&b, e, s));
            assert!((pa[0] - pb[0]).abs() < 1e-8 && (pa[1] - pb[1]).abs() < 1e-8);
        }
        // the closed form for two minima is the recursive split, shifted or not
        for zone in [two(10.0, 6.0, 4.0), two(3.0, 9.0, 2.5)] {
            for shift in [0.0, 0.3, -0.2] {
                let sp = zone.splitter(shift);
                for (e, s) in [(0.5, -0.5), (3.0, 0.7), (8.0, -1.2), (4.2, 0.1)] {
                    let mut fast = [0.0; 4];
                    sp.parts(e, s, &mut fast);
                    let mut slow = [0.0; 4];
                    zone.split(e, s, 0, 1, 0.0, shift, &mut slow);
                    assert!(
                        fast.iter().zip(&slow).all(|(a, b)| (a - b).abs() < 1e-12),
                        "{fast:?} vs {slow:?}"
                    );
                }
            }
        }
        // three minima: the sum holds at every level
        let three = Zone {
            minima: smallvec![(-2.0, 8.0), (0.0, 5.0), (2.0, 7.0)],
            saddles: smallvec![(-1.0, 3.0), (1.0, 1.0)],
        };
        for (e, s) in [(0.5, -1.5), (2.0, 0.2), (4.0, -0.3), (6.5, 1.8)] {
            let p = parts(&three, e, s);
            assert!((p.iter().sum::<f64>() - e).abs() < 1e-12, "{p:?} vs {e}");
        }
    }
}
