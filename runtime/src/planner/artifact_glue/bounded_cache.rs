//! [`BoundedCache`]: values built on first use, at most `capacity` kept at once; the one
//! used least recently is dropped to make room.
//!
//! The [`crate::planner::SystemContext`] keeps its projectors and collision validators in such
//! caches: a graph has a few sets per transition, each sized by the whole system (its
//! Jacobians are rows × nv), so building them all up front made memory grow with the cube
//! of the number of objects. A dropped value is rebuilt from its description when needed
//! again; callers set every right-hand side before use, so a rebuilt projector behaves as
//! the dropped one did.

/// Values indexed by `0..len`, built on demand.
pub(crate) struct BoundedCache<V> {
    slots: Vec<Option<V>>,
    /// Last use of each slot (a counter value).
    used: Vec<u64>,
    live: usize,
    capacity: usize,
    clock: u64,
    builds: usize,
}

impl<V> BoundedCache<V> {
    /// A cache of `len` slots keeping at most `capacity` (at least 1) values.
    pub(crate) fn new(len: usize, capacity: usize) -> BoundedCache<V> {
        BoundedCache {
            slots: std::iter::repeat_with(|| None).take(len).collect(),
            used: vec![0; len],
            live: 0,
            capacity: capacity.max(1),
            clock: 0,
            builds: 0,
        }
    }

    /// The value of slot `id`, built by `build` if it is not kept.
    pub(crate) fn get_or_try_build<E>(
        &mut self,
        id: usize,
        build: impl FnOnce() -> Result<V, E>,
    ) -> Result<&mut V, E> {
        self.clock += 1;
        self.used[id] = self.clock;
        if self.slots[id].is_none() {
            // Built first: a failed build drops nothing.
            let value = build()?;
            if self.live >= self.capacity {
                self.drop_least_recent(id);
            }
            self.slots[id] = Some(value);
            self.live += 1;
            self.builds += 1;
        }
        Ok(self.slots[id].as_mut().expect("the slot was just filled"))
    }

    /// Values built so far (a value dropped and built again counts twice).
    pub(crate) fn builds(&self) -> usize {
        self.builds
    }

    fn drop_least_recent(&mut self, keep: usize) {
        let victim = (0..self.slots.len())
            .filter(|&i| i != keep && self.slots[i].is_some())
            .min_by_key(|&i| self.used[i]);
        if let Some(i) = victim {
            self.slots[i] = None;
            self.live -= 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keeps_at_most_capacity_and_drops_the_least_recent() {
        let mut c: BoundedCache<usize> = BoundedCache::new(4, 2);
        let build = |i: usize| move || Ok::<usize, ()>(i * 10);
        assert_eq!(*c.get_or_try_build(0, build(0)).unwrap(), 0);
        assert_eq!(*c.get_or_try_build(1, build(1)).unwrap(), 10);
        let _ = c.get_or_try_build(0, build(0)).unwrap(); // 0 is now the most recent
        let _ = c.get_or_try_build(2, build(2)).unwrap(); // drops 1
        assert_eq!(c.builds(), 3);
        let _ = c.get_or_try_build(0, build(0)).unwrap();
        assert_eq!(c.builds(), 3, "0 was kept");
        let _ = c.get_or_try_build(1, build(1)).unwrap();
        assert_eq!(c.builds(), 4, "1 was dropped and is built again");
        assert!(c.get_or_try_build(3, || Err::<usize, ()>(())).is_err());
        assert_eq!(c.live, 2);
    }
}
