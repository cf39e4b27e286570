//! The memo of one free space: an answer per pair of the problem's points,
//! planned once. A dense triangular table while that is small (the common
//! case, and the fastest), a table hashed by pair beyond, so that memory
//! grows with the pairs asked and not with the square of the points (40,000
//! points would need 38 GB dense).

use std::collections::HashMap;
use std::hash::{BuildHasherDefault, Hasher};
use std::sync::{Arc, Mutex, OnceLock};

/// Above this many pairs the memo is hashed: 2^21 slots of about 56 bytes,
/// some 120 MB, is as much as a dense table may take.
const DENSE_PAIRS: usize = 1 << 21;

/// Locks of the hashed memo, so that threads planning different pairs
/// rarely wait for each other.
const SHARDS: usize = 64;

/// One pair's answer, planned at most once.
pub(super) type Slot<A> = OnceLock<A>;

pub(super) enum Memo<A> {
    /// Pairs (i <= j) of `n` points, row by row.
    Dense { n: usize, slots: Vec<Slot<A>> },
    /// Slots of the pairs asked so far, by `i << 32 | j`, in shards by the
    /// pair's hash.
    Hashed(Vec<Mutex<Shard<A>>>),
}

type Shard<A> = HashMap<u64, Arc<Slot<A>>, BuildHasherDefault<PairHasher>>;

impl<A> Memo<A> {
    /// An empty memo for `n` points.
    pub(super) fn new(n: usize) -> Memo<A> {
        let pairs = n.saturating_mul(n.saturating_add(1)) / 2;
        if pairs <= DENSE_PAIRS {
            Memo::Dense {
                n,
                slots: (0..pairs).map(|_| OnceLock::new()).collect(),
            }
        } else {
            Memo::Hashed((0..SHARDS).map(|_| Mutex::default()).collect())
        }
    }

    /// Calls `f` with the slot of pair (i, j), i <= j; the slot is made
    /// when first asked for. `f` runs outside any lock.
    pub(super) fn with<T>(&self, i: usize, j: usize, f: impl FnOnce(&Slot<A>) -> T) -> T {
        debug_assert!(i <= j);
        match self {
            Memo::Dense { n, slots } => f(&slots[i * n - i * (i + 1) / 2 + j]),
            Memo::Hashed(shards) => {
                let key = ((i as u64) << 32) | j as u64;
                let shard = &shards[shard_of(key)];
                let slot = {
                    let mut map = shard.lock().unwrap_or_else(|e| e.into_inner());
                    map.entry(key).or_default().clone()
                };
                f(&slot)
            }
        }
    }
}

/// The shard of a pair: from a hash other than the map's own, whose top
/// bits the map keeps in its tags, so that the keys of one shard still
/// differ there.
fn shard_of(key: u64) -> usize {
    (key.wrapping_mul(0xD6E8_FEB8_6659_FD93) >> 58) as usize % SHARDS
}

/// Spreads a pair key over 64 bits (a multiplicative hash: pairs are
/// dense small integers, not chosen by an adversary).
fn mix(key: u64) -> u64 {
    (key ^ (key >> 29)).wrapping_mul(0x9E37_79B9_7F4A_7C15)
}

/// The hasher of pair keys: [`mix`] of the one u64 written.
#[derive(Default)]
pub(super) struct PairHasher(u64);

impl Hasher for PairHasher {
    fn finish(&self) -> u64 {
        mix(self.0)
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 = (self.0 << 8) | u64::from(b);
        }
    }

    fn write_u64(&mut self, key: u64) {
        self.0 = key;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Both forms give each pair its own slot, kept between calls.
    #[test]
    fn every_pair_has_one_slot_in_both_forms() {
        let dense: Memo<(usize, usize)> = Memo::new(40);
        let hashed: Memo<(usize, usize)> =
            Memo::Hashed((0..SHARDS).map(|_| Mutex::default()).collect());
        assert!(matches!(dense, Memo::Dense { .. }));
        assert!(matches!(Memo::<u8>::new(40_000), Memo::Hashed(_)));
        for memo in [&dense, &hashed] {
            for i in 0..40 {
                for j in i..40 {
                    assert!(
                        memo.with(i, j, |s| s.set((i, j)).is_ok()),
                        "({i}, {j}) taken"
                    );
                }
            }
            for i in 0..40 {
                for j in i..40 {
                    assert_eq!(memo.with(i, j, |s| *s.get().unwrap()), (i, j));
                }
            }
        }
    }
}
