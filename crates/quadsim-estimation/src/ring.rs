//! [`Ring`]: a first-in first-out queue of fixed capacity, allocated once.

/// A FIFO of at most `capacity` items; pushing onto a full ring drops the oldest (and counts it).
#[derive(Debug, Clone)]
pub(crate) struct Ring<T: Copy> {
    items: Vec<T>,
    head: usize,
    len: usize,
    dropped: u64,
}

impl<T: Copy> Ring<T> {
    /// A ring of `capacity` (at least 1) slots, filled with `fill`.
    pub(crate) fn new(capacity: usize, fill: T) -> Self {
        Self {
            items: vec![fill; capacity.max(1)],
            head: 0,
            len: 0,
            dropped: 0,
        }
    }

    pub(crate) fn clear(&mut self) {
        self.head = 0;
        self.len = 0;
    }

    pub(crate) fn len(&self) -> usize {
        self.len
    }

    pub(crate) fn push(&mut self, item: T) {
        if self.len == self.items.len() {
            self.head = (self.head + 1) % self.items.len();
            self.len -= 1;
            self.dropped += 1;
        }
        let slot = (self.head + self.len) % self.items.len();
        self.items[slot] = item;
        self.len += 1;
    }

    pub(crate) fn front(&self) -> Option<&T> {
        (self.len > 0).then(|| &self.items[self.head])
    }

    pub(crate) fn pop(&mut self) -> Option<T> {
        let item = *self.front()?;
        self.head = (self.head + 1) % self.items.len();
        self.len -= 1;
        Some(item)
    }

    /// The `i`-th oldest item.
    pub(crate) fn get(&self, i: usize) -> Option<&T> {
        (i < self.len).then(|| &self.items[(self.head + i) % self.items.len()])
    }

    /// Items dropped because the ring was full.
    pub(crate) fn dropped(&self) -> u64 {
        self.dropped
    }
}

#[cfg(test)]
mod tests {
    use super::Ring;

    #[test]
    fn keeps_order_and_drops_the_oldest_when_full() {
        let mut r = Ring::new(3, 0);
        for i in 1..=4 {
            r.push(i);
        }
        assert_eq!(r.dropped(), 1);
        assert_eq!((r.get(0), r.get(2), r.get(3)), (Some(&2), Some(&4), None));
        assert_eq!(r.pop(), Some(2));
        r.push(5);
        assert_eq!(r.len(), 3);
        assert_eq!(
            [r.pop(), r.pop(), r.pop(), r.pop()],
            [Some(3), Some(4), Some(5), None]
        );
        r.push(7);
        r.clear();
        assert_eq!(r.front(), None);
    }
}
