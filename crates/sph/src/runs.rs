//! Runs of busy particles: the per-step loops walk the particles that are not idle walls
//! (`Neighbours::idle_now`) as maximal runs of consecutive indices, so an idle wall costs
//! nothing per step, not even a test of its flag.
//!
//! Particles are sorted by cell, so the moving material and the walls in reach of it sit in
//! runs with the idle walls between them. A run longer than `CHUNK` is cut into
//! pieces of `CHUNK` (the pieces are the parallel tasks); without idle walls the runs are
//! the whole store cut into pieces, i.e. the loops see every particle as before. Each loop
//! does for a particle of a run exactly what it did for it before, so results do not move.

use std::ops::Range;

/// Longest piece of a run (the grain of the parallel loops over runs).
pub(crate) const CHUNK: usize = 256;

/// Maximal runs of `!idle[i]`, each cut into pieces of at most `CHUNK`; `0..n` cut into
/// pieces when `idle` is empty (nothing is idle).
pub(crate) fn busy_runs(idle: &[bool], n: usize) -> Vec<Range<usize>> {
    let mut runs = Vec::new();
    let mut push = |a: usize, b: usize| {
        let mut s = a;
        while s < b {
            let e = (s + CHUNK).min(b);
            runs.push(s..e);
            s = e;
        }
    };
    if idle.is_empty() {
        push(0, n);
        return runs;
    }
    let mut start = None;
    for (i, &idle_i) in idle.iter().enumerate() {
        match (idle_i, start) {
            (false, None) => start = Some(i),
            (true, Some(a)) => {
                push(a, i);
                start = None;
            }
            _ => {}
        }
    }
    if let Some(a) = start {
        push(a, idle.len());
    }
    runs
}

/// The sub-slices of `s` at `runs` (sorted, disjoint, within `s`), in order: the parallel
/// loops zip them with the runs.
pub(crate) fn split_runs<'a, T>(mut s: &'a mut [T], runs: &[Range<usize>]) -> Vec<&'a mut [T]> {
    let mut out = Vec::with_capacity(runs.len());
    let mut at = 0;
    for r in runs {
        let rest = std::mem::take(&mut s);
        let (_, tail) = rest.split_at_mut(r.start - at);
        let (piece, tail) = tail.split_at_mut(r.end - r.start);
        out.push(piece);
        s = tail;
        at = r.end;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn runs_cover_exactly_the_busy_particles_in_order() {
        // Every pattern of 12 flags: the runs list each busy index once, in order, none idle.
        for bits in 0u32..(1 << 12) {
            let idle: Vec<bool> = (0..12).map(|k| bits >> k & 1 == 1).collect();
            let runs = busy_runs(&idle, idle.len());
            let listed: Vec<usize> = runs.iter().flat_map(|r| r.clone()).collect();
            let busy: Vec<usize> = (0..12).filter(|&i| !idle[i]).collect();
            assert_eq!(listed, busy, "{idle:?}");
        }
        let all = busy_runs(&[], 3 * CHUNK + 5);
        assert_eq!(all.len(), 4);
        assert_eq!(all.iter().map(|r| r.len()).sum::<usize>(), 3 * CHUNK + 5);
        let long = vec![false; 2 * CHUNK + 1];
        assert!(busy_runs(&long, long.len())
            .iter()
            .all(|r| r.len() <= CHUNK));
    }

    #[test]
    fn split_runs_gives_the_slices_of_the_runs() {
        let mut v: Vec<usize> = (0..20).collect();
        let runs = vec![1..3, 3..4, 7..12, 19..20];
        let parts = split_runs(&mut v, &runs);
        for (p, r) in parts.iter().zip(&runs) {
            assert_eq!(p.to_vec(), r.clone().collect::<Vec<_>>());
        }
    }
}
