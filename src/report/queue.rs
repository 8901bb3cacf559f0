//! A queue of work items (cells of a map, samples of a mistuning study) that a study takes in
//! batches: a batch of more than one is solved in parallel, each result passed on as it is
//! finished (so a journal keeps up with the work, and no thread waits for a batch's slowest).

use std::sync::mpsc;

use rayon::prelude::*;

/// The indices start, start + step, … (`count` of them): a shard's samples without a list of
/// them (a list is 8 bytes a sample, 80 MB for 10⁷).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Steps {
    /// The first index.
    pub start: usize,
    /// The distance between two.
    pub step: usize,
    /// How many.
    pub count: usize,
}

impl Steps {
    /// The `i`-th index (0-based); `None` past the end.
    pub fn get(&self, i: usize) -> Option<usize> {
        (i < self.count).then(|| self.start + i * self.step)
    }

    /// How many indices.
    pub fn len(&self) -> usize {
        self.count
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.count == 0
    }

    /// The indices after the first `n`.
    pub fn after(self, n: usize) -> Steps {
        let n = n.min(self.count);
        Steps {
            start: self.start + n * self.step,
            count: self.count - n,
            ..self
        }
    }
}

/// The items of a queue: a list, or a progression.
#[derive(Debug, Clone, PartialEq, Eq)]
enum Items {
    List(Vec<usize>),
    Steps(Steps),
}

/// The items still to solve, in order.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Queue {
    items: Items,
    next: usize,
}

impl Queue {
    /// A queue of `items`.
    pub fn new(items: Vec<usize>) -> Self {
        Self {
            items: Items::List(items),
            next: 0,
        }
    }

    /// A queue of the progression `steps`, held as three numbers.
    pub fn steps(steps: Steps) -> Self {
        Self {
            items: Items::Steps(steps),
            next: 0,
        }
    }

    fn len(&self) -> usize {
        match &self.items {
            Items::List(v) => v.len(),
            Items::Steps(s) => s.count,
        }
    }

    /// Items `from` … `from + n − 1`.
    fn slice(&self, from: usize, n: usize) -> Vec<usize> {
        match &self.items {
            Items::List(v) => v[from..from + n].to_vec(),
            Items::Steps(s) => (from..from + n).filter_map(|i| s.get(i)).collect(),
        }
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
        let batch = self.slice(self.next, n);
        self.next += n;
        if n <= 1 {
            batch.iter().for_each(|&i| emit(solve(i)));
        } else if rayon::current_thread_index().is_none() {
            let (tx, rx) = mpsc::channel();
            let solve = &solve;
            rayon::in_place_scope(|scope| {
                for &i in &batch {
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
    pub fn upcoming(&self, n: usize) -> Vec<usize> {
        self.slice(self.next, n.min(self.left()))
    }

    /// How many items are left.
    pub fn left(&self) -> usize {
        self.len() - self.next
    }

    /// Fraction taken, 0 to 1 (1 for an empty queue).
    pub fn progress(&self) -> f64 {
        if self.len() == 0 {
            1.0
        } else {
            self.next as f64 / self.len() as f64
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

    #[test]
    fn a_progression_queues_what_its_list_would() {
        let steps = Steps {
            start: 2,
            step: 3,
            count: 7,
        };
        let list: Vec<usize> = (2..23).step_by(3).collect();
        assert_eq!(list.len(), 7);
        assert_eq!((0..8).map(|i| steps.get(i)).collect::<Vec<_>>(), {
            let mut v: Vec<Option<usize>> = list.iter().copied().map(Some).collect();
            v.push(None);
            v
        });
        assert_eq!(steps.after(3).get(0), Some(list[3]));
        assert_eq!(steps.after(9).len(), 0);
        let (mut a, mut b) = (Queue::steps(steps), Queue::new(list));
        assert_eq!(a.upcoming(4), b.upcoming(4));
        let (mut ga, mut gb) = (Vec::new(), Vec::new());
        a.take_each(1, |i| i, &mut |p| ga.push(p));
        b.take_each(1, |i| i, &mut |p| gb.push(p));
        assert_eq!((ga, a.left(), a.progress()), (gb, b.left(), b.progress()));
        assert_eq!(a.upcoming(100), b.upcoming(100));
    }
}
