//! A small seeded generator (splitmix64) and the Fisher–Yates shuffle of the
//! hs literals. The solver needs only a reproducible permutation per seed,
//! so a dozen lines of its own beat a dependency on `rand`.

/// SplitMix64 (Steele, Lea and Flood): one 64-bit state, full period,
/// statistically good enough for shuffling a handful of literals.
#[derive(Debug, Clone)]
pub struct SplitMix64(u64);

impl SplitMix64 {
    /// A generator starting from `seed`.
    pub fn new(seed: u64) -> SplitMix64 {
        SplitMix64(seed)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }

    /// A number in `0..n` (`n > 0`), by rejection so that no value is favoured.
    pub fn below(&mut self, n: u64) -> u64 {
        let zone = u64::MAX - u64::MAX % n;
        loop {
            let v = self.next_u64();
            if v < zone {
                return v % n;
            }
        }
    }
}

/// Shuffles `items` in place (Fisher–Yates), the same way for the same seed.
pub fn shuffle<T>(items: &mut [T], rng: &mut SplitMix64) {
    for i in (1..items.len()).rev() {
        let j = rng.below(i as u64 + 1) as usize;
        items.swap(i, j);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Committed values, printed once from this code: a checkpoint written
    // today must replay the same draws tomorrow, so a change to the
    // generator or the shuffle has to fail here, not in a replay.

    #[test]
    fn seed_7_gives_its_committed_draws() {
        let mut rng = SplitMix64::new(7);
        let draws: Vec<u64> = (0..4).map(|_| rng.next_u64()).collect();
        assert_eq!(
            draws,
            [
                0x63cb_e1e4_5932_0dd7,
                0x044c_3cd7_f43c_661c,
                0xe698_4080_bab1_2a02,
                0x953a_eb70_673e_29cb,
            ]
        );
    }

    #[test]
    fn seed_7_gives_its_committed_permutation() {
        let mut items: Vec<u32> = (0..10).collect();
        shuffle(&mut items, &mut SplitMix64::new(7));
        assert_eq!(items, [8, 1, 5, 9, 0, 4, 3, 2, 6, 7]);
    }

    #[test]
    fn a_shuffle_is_a_permutation_and_seeds_differ() {
        let base: Vec<u32> = (0..10).collect();
        let mut a = base.clone();
        let mut b = base.clone();
        shuffle(&mut a, &mut SplitMix64::new(1));
        shuffle(&mut b, &mut SplitMix64::new(2));
        let mut sorted = a.clone();
        sorted.sort_unstable();
        assert_eq!(sorted, base);
        assert_ne!(a, b, "two seeds give two orders of ten items");
    }
}
