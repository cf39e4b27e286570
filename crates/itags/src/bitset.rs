//! A fixed-capacity set of small integers, stored as 64-bit words.
//!
//! Used for the precedence closure and for allocations (one run of words per
//! task). Hash, equality and order look at the words only, so equal sets of
//! equal capacity compare equal.

/// A set of `0..capacity`, one bit per member.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct BitSet {
    words: Vec<u64>,
}

impl BitSet {
    /// An empty set that can hold `0..capacity`.
    pub fn new(capacity: usize) -> BitSet {
        BitSet {
            words: vec![0; capacity.div_ceil(64)],
        }
    }

    /// Adds `i`; false if it was already there.
    #[inline]
    pub fn insert(&mut self, i: usize) -> bool {
        let (w, b) = (i / 64, 1u64 << (i % 64));
        let fresh = self.words[w] & b == 0;
        self.words[w] |= b;
        fresh
    }

    /// Removes `i` (nothing happens if it is absent).
    pub fn remove(&mut self, i: usize) {
        self.words[i / 64] &= !(1u64 << (i % 64));
    }

    /// Whether `i` is a member (false beyond the capacity).
    #[inline]
    pub fn contains(&self, i: usize) -> bool {
        self.words
            .get(i / 64)
            .is_some_and(|w| w & (1u64 << (i % 64)) != 0)
    }

    /// Adds every member of `other` (of the same capacity).
    pub fn union_with(&mut self, other: &BitSet) {
        for (a, b) in self.words.iter_mut().zip(&other.words) {
            *a |= b;
        }
    }

    /// The number of members.
    pub fn len(&self) -> usize {
        self.words.iter().map(|w| w.count_ones() as usize).sum()
    }

    /// Whether there is no member.
    pub fn is_empty(&self) -> bool {
        self.words.iter().all(|&w| w == 0)
    }

    /// Members in increasing order.
    pub fn iter(&self) -> impl Iterator<Item = usize> + '_ {
        self.iter_words(0..self.words.len())
    }

    /// Members stored in the given range of words, in increasing order,
    /// numbered from the range's first bit (one row of a matrix of bits).
    #[inline]
    pub(crate) fn iter_words(
        &self,
        words: std::ops::Range<usize>,
    ) -> impl Iterator<Item = usize> + '_ {
        self.words[words].iter().enumerate().flat_map(|(wi, &w)| {
            let mut rest = w;
            std::iter::from_fn(move || {
                (rest != 0).then(|| {
                    let b = rest.trailing_zeros() as usize;
                    rest &= rest - 1;
                    wi * 64 + b
                })
            })
        })
    }

    /// The number of words (capacity / 64, rounded up).
    pub(crate) fn word_count(&self) -> usize {
        self.words.len()
    }

    /// Bytes held on the heap, for memory accounting.
    pub(crate) fn heap_bytes(&self) -> usize {
        self.words.capacity() * std::mem::size_of::<u64>()
    }
}

#[cfg(test)]
mod tests {
    use super::BitSet;

    #[test]
    fn insert_contains_union() {
        let mut a = BitSet::new(100);
        assert!(a.insert(5));
        assert!(!a.insert(5));
        a.insert(64);
        let mut b = BitSet::new(100);
        b.insert(99);
        a.union_with(&b);
        assert_eq!(a.iter().collect::<Vec<_>>(), vec![5, 64, 99]);
        assert_eq!(a.len(), 3);
        assert!(!a.contains(6) && !a.contains(1000));
        a.remove(64);
        assert!(!a.contains(64));
        let mut s = BitSet::new(130);
        s.insert(129);
        s.insert(3);
        assert_eq!(s.iter().collect::<Vec<_>>(), vec![3, 129]);
        assert_eq!(s.iter_words(2..3).collect::<Vec<_>>(), vec![1]);
    }
}
