//! Deterministic random streams keyed by (master seed, learner index, trial index).
//!
//! Every random draw in coachgym comes from a stream made here, so a result depends only on the keys and never
//! on thread count, batch split or order of execution.

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// The random generator used throughout coachgym: ChaCha8, portable and fast, the same bits on every platform.
pub type Rng = ChaCha8Rng;

/// Purpose tags that keep independent uses of the same (seed, learner, trial) apart.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
#[repr(u64)]
pub enum Purpose {
    /// Drawing a learner's parameters from a population.
    Population = 1,
    /// Noise inside one trial (motor, planning, timing, camera).
    Trial = 2,
    /// Anything an environment draws at reset (for example a start configuration).
    Reset = 3,
    /// Camera measurement noise.
    Camera = 4,
    /// The probe trials the progress reward runs on a copy of the learner (camera noise of its practice
    /// trials and of the probe itself).
    Probe = 5,
    /// Resampling simulated learners after a run (the papers' per-subject samples in `reproduce`).
    Resample = 6,
    /// What the copy of the learner learns from its practice trials before the probe (the progress reward's
    /// `probe_settle`).
    ProbeLearning = 7,
}

/// SplitMix64 finaliser: a bijective avalanche mix of a 64-bit word.
const fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The stream for `(seed, learner, trial, purpose)`.
///
/// The four keys are mixed into a 256-bit ChaCha key, so streams for different keys are independent and the
/// same keys always give the same stream.
pub fn stream(seed: u64, learner: u64, trial: u64, purpose: Purpose) -> Rng {
    let mut key = [0u8; 32];
    let words = [
        mix(seed ^ 0x9e37_79b9_7f4a_7c15),
        mix(learner.wrapping_add(0x6a09_e667_f3bc_c908) ^ mix(seed)),
        mix(trial.wrapping_add(0xbb67_ae85_84ca_a73b) ^ mix(learner ^ seed.rotate_left(17))),
        mix(purpose as u64 ^ mix(trial ^ learner.rotate_left(29) ^ seed.rotate_left(41))),
    ];
    for (chunk, w) in key.chunks_exact_mut(8).zip(words) {
        chunk.copy_from_slice(&w.to_le_bytes());
    }
    ChaCha8Rng::from_seed(key)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::Rng as _;

    #[test]
    fn same_keys_same_bits_other_keys_other_bits() {
        let a: [u64; 4] = stream(7, 3, 11, Purpose::Trial).random();
        let b: [u64; 4] = stream(7, 3, 11, Purpose::Trial).random();
        assert_eq!(a, b);
        for other in [
            stream(8, 3, 11, Purpose::Trial),
            stream(7, 4, 11, Purpose::Trial),
            stream(7, 3, 12, Purpose::Trial),
            stream(7, 3, 11, Purpose::Population),
            stream(7, 11, 3, Purpose::Trial),
        ] {
            let mut other = other;
            let c: [u64; 4] = other.random();
            assert_ne!(a, c);
        }
    }
}
