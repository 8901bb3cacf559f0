//! A queue of work items (cells of a map, samples of a mistuning study) that a study takes in
//! batches: a batch of more than one is solved in parallel, each result passed on as it is
//! finished (so a journal keeps up with the work, and no thread waits for a batch's slowest).

use std::sync::mpsc;

use rayon::prelude::*;

/// The items still to solve, in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Queue {
    items: Vec<usize>,
    next: usize,
}

impl Queue {
    /// A queue of `items`.
    pub fn new(items: Vec<usize>) -> Self {
        Self { items, next: 0 }
    }

    /// Solves the next `budget` items (at most those left) by `solve` and passes each result to
    /// `emit`: one alone on this thread; more in parallel on rayon's pool, in the order they
    /// finish when the caller is outside the pool (this thread passes them on while the pool
    /// solves), in queue order from inside it (a pool thread must not wait on its own pool).
    pub fn take_each<P: Send>(
        &mut self,
        budget: u64,
        solve: impl Fn(usize) -> P + Sync,
        emit: &mut dyn FnMut(P),
    ) {
        let n = usize::try_from(budget)
            .unwrap_or(usize::MAX)
            .min(self.left());
        let batch = &self.items[self.next..self.next + n];
        self.next += n;
        if n <= 1 {
            batch.iter().for_each(|&i| emit(solve(i)));
        } else if rayon::current_thread_index().is_none() {
            let (tx, rx) = mpsc::channel();
            let solve = &solve;
            rayon::in_place_scope(|scope| {
                for &i in batch {
                    let tx = tx.clone();
                    scope.spawn(move |_| {
                        // The receiver lives until every sender is gone.
                        let _ = tx.send(solve(i));
                    });
                }
                drop(tx);
                rx.into_iter().for_each(&mut *emit);
            });
        } else {
            let solved: Vec<P> = batch.par_iter().map(|&i| solve(i)).collect();
            solved.into_iter().for_each(emit);
        }
    }

    /// The next `n` items (at most those left): what `take_each(n, …)` takes next.
    pub fn upcoming(&self, n: usize) -> &[usize] {
        &self.items[self.next..self.next + n.min(self.left())]
    }

    /// How many items are left.
    pub fn left(&self) -> usize {
        self.items.len() - self.next
    }

    /// Fraction taken, 0 to 1 (1 for an empty queue).
    pub fn progress(&self) -> f64 {
        if self.items.is_empty() {
            1.0
        } else {
            self.next as f64 / self.items.len() as f64
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_item_once_and_the_queue_stops_at_its_end() {
        let mut q = Queue::new(vec![5, 3, 8, 1]);
        let mut got = Vec::new();
        q.take_each(1, |i| i * 10, &mut |p| got.push(p));
        assert_eq!(got, [50]);
        q.take_each(2, |i| i * 10, &mut |p| got.push(p));
        assert_eq!(q.progress(), 0.75);
        q.take_each(u64::MAX, |i| i * 10, &mut |p| got.push(p));
        got[1..3].sort();
        assert_eq!(got, [50, 30, 80, 10]);
        q.take_each(3, |i| i, &mut |p| got.push(p));
        assert_eq!((q.left(), got.len()), (0, 4));
        assert_eq!(Queue::new(vec![]).progress(), 1.0);
        // From inside the pool the batch comes in queue order.
        let mut q = Queue::new((0..20).collect());
        let mut inside = Vec::new();
        rayon::ThreadPoolBuilder::new()
            .num_threads(1)
            .build()
            .unwrap()
            .install(|| q.take_each(u64::MAX, |i| i, &mut |p| inside.push(p)));
        assert_eq!(inside, (0..20).collect::<Vec<_>>());
    }
}
