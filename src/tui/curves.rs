//! Response curves: the points of one run, the labels that tell curves apart, and the preset
//! family whose runs play one after another.

use std::collections::VecDeque;

use crate::model::params::{Params, SPECS};
use crate::model::topology;
use crate::preset::Preset;
use crate::sim::PeriodPoint;
use crate::sim::hb::Bifurcation;

use super::protocol::SteadyPoint;
use super::stepping::HIDDEN_KEYS;
use super::view::value;
use crate::model::channel::Read;

/// One response curve: the parameters it ran with and its period points, and the steady-state
/// (harmonic-balance) curve of the same parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct Curve {
    /// Parameters of the run.
    pub params: Params,
    /// Amplitude points as they came from the engine (exported as is).
    pub points: Vec<PeriodPoint>,
    /// The steady-state curve, in continuation order (may turn back at folds).
    pub steady: Vec<SteadyPoint>,
    /// Whether the steady-state curve is complete.
    pub steady_finished: bool,
    /// The finished steady-state curve's peaks solved between its points: (read, f [Hz],
    /// value [m]); empty until then (and for a ring's summaries).
    pub steady_peaks: Vec<(Read, f64, f64)>,
    /// The backbone of the nonlinear mode its forcing excites (empty until the steady curve
    /// is finished, or where there is none).
    pub backbone: Vec<PeriodPoint>,
    /// How many blades its model has (its points' first bodies).
    pub blades: usize,
    /// What its points keep ([`Channels::kept`](crate::model::channel::Channels::kept)).
    pub kept: Vec<Read>,
}

impl Curve {
    /// An empty curve of a run with `params`.
    pub fn new(params: Params) -> Self {
        let channels = topology::channels(&params);
        Self {
            blades: channels.blades,
            kept: channels.kept.iter().map(|c| c.read).collect(),
            params,
            points: Vec::new(),
            steady: Vec::new(),
            steady_finished: false,
            steady_peaks: Vec::new(),
            backbone: Vec::new(),
        }
    }
    /// Whether it has no points yet.
    pub fn is_empty(&self) -> bool {
        self.points.is_empty()
    }
    /// Appends one period point.
    pub(super) fn push(&mut self, p: PeriodPoint) {
        self.points.push(p);
    }

    /// Whether its points give `r`: a channel they keep, or a reduction over them (the
    /// largest blade, the largest contact), which every curve gives.
    pub fn has(&self, r: Read) -> bool {
        r.is_reduction() || self.kept.contains(&r)
    }

    /// The sweep's points of `r`: (f [Hz], value [m]).
    pub fn series(&self, r: Read) -> Vec<(f64, f64)> {
        let b = self.blades;
        self.points
            .iter()
            .map(|p| (p.f_hz, value(r, p, b)))
            .collect()
    }

    /// The steady-state curve of `r` [m] cut into stretches of one stability, each as
    /// (stable, [(f [Hz], value [m])]); neighbouring stretches share their boundary point so
    /// the line stays whole. A point of unknown stability counts as stable.
    pub fn steady_stretches(&self, r: Read) -> Vec<(bool, Vec<(f64, f64)>)> {
        let mut out: Vec<(bool, Vec<(f64, f64)>)> = Vec::new();
        for p in &self.steady {
            let stable = p.stable != Some(false);
            let xy = (p.point.f_hz, value(r, &p.point, self.blades));
            match out.last_mut() {
                Some((s, v)) if *s == stable => v.push(xy),
                Some((_, v)) => {
                    let join = *v.last().unwrap();
                    out.push((stable, vec![join, xy]));
                }
                None => out.push((stable, vec![xy])),
            }
        }
        out
    }

    /// The backbone of `r` [m]: (f [Hz], value [m]) from the smallest amplitude up.
    pub fn backbone_series(&self, r: Read) -> Vec<(f64, f64)> {
        (self.backbone.iter())
            .map(|p| (p.f_hz, value(r, p, self.blades)))
            .collect()
    }

    /// The located bifurcations of the steady-state curve, with their points of `r`:
    /// (what happens, (f [Hz], value [m])).
    pub fn steady_bifurcations(&self, r: Read) -> Vec<(Bifurcation, (f64, f64))> {
        (self.steady.iter())
            .filter_map(|p| {
                let kind = p.bifurcation?;
                Some((kind, (p.point.f_hz, value(r, &p.point, self.blades))))
            })
            .collect()
    }

    /// The whole steady-state curve of `r`: (f [Hz], value [m]) in continuation order.
    pub fn steady_series(&self, r: Read) -> Vec<(f64, f64)> {
        self.steady
            .iter()
            .map(|p| (p.point.f_hz, value(r, &p.point, self.blades)))
            .collect()
    }

    /// The peak of `r` on the steady-state curve: (f [Hz], a [m]), solved between the points
    /// once the curve is finished, else the points' own (refined to their parabola).
    pub fn steady_peak_m(&self, r: Read) -> Option<(f64, f64)> {
        self.steady_peaks
            .iter()
            .find(|(q, _, _)| *q == r)
            .map(|&(_, f, a)| (f, a))
            .or_else(|| crate::report::refined_peak(&self.steady_series(r)))
    }

    /// The peak of `r` on the steady-state curve: (f [Hz], a [mm]).
    pub fn steady_peak(&self, r: Read) -> Option<(f64, f64)> {
        self.steady_peak_m(r).map(|(f, a)| (f, a * 1e3))
    }
}

/// Labels naming what differs between curves: for each curve, `key = value` of every shown
/// key whose value is not the same in all of them ("" when they are all alike).
pub fn curve_labels(params: &[&Params]) -> Vec<String> {
    let mut keys: Vec<&str> = Vec::new();
    for s in SPECS.iter().filter(|s| !HIDDEN_KEYS.contains(&s.key)) {
        // Only keys that mean something for some curve, and that are set rather than derived
        // (a ring's ratio is eo/N: name those).
        if !params.iter().any(|p| topology::applies(p, s.key))
            || params.iter().all(|p| topology::derived(p, s.key))
        {
            continue;
        }
        let first = params.first().and_then(|p| p.get(s.key));
        if params.iter().any(|p| p.get(s.key) != first) {
            keys.push(s.key);
        }
    }
    // A swept direction also swaps f_start and f_end: name the direction only.
    if keys.contains(&"direction") {
        keys.retain(|k| !matches!(*k, "f_start" | "f_end"));
    }
    let keys = telling_order(params, keys);
    // Each curve names only the keys that mean something for it (direct contact's ft, the
    // element's ft1 and ft2), and one friction force by one name: ft where ft1 = ft2.
    params
        .iter()
        .map(|p| {
            let same_ft = p.get("ft1") == p.get("ft2");
            let mut shown: Vec<&str> = Vec::new();
            for k in &keys {
                let k = match *k {
                    "ft1" | "ft2" if same_ft => "ft",
                    k => k,
                };
                let applies = topology::applies(p, k) || (k == "ft" && same_ft);
                if applies && !shown.contains(&k) {
                    shown.push(k);
                }
            }
            shown
                .iter()
                .map(|k| format!("{k} = {}", p.get(k).unwrap_or_default()))
                .collect::<Vec<_>>()
                .join(", ")
        })
        .collect()
}

/// `keys` ordered so that the first tell the most curves apart: a label cut short to fit
/// keeps what distinguishes its curve. Greedy: each next key is the one (the earliest of
/// equals) that separates the most pairs of curves the keys before it leave alike; keys that
/// separate none keep their order at the end. The friction forces (ft, ft1, ft2) go as one.
fn telling_order<'k>(params: &[&Params], keys: Vec<&'k str>) -> Vec<&'k str> {
    fn group_of(k: &str) -> &str {
        if k.starts_with("ft") { "ft" } else { k }
    }
    let mut groups: Vec<Vec<&'k str>> = Vec::new();
    for k in keys {
        match groups.iter_mut().find(|g| group_of(g[0]) == group_of(k)) {
            Some(g) => g.push(k),
            None => groups.push(vec![k]),
        }
    }
    let n = params.len();
    let mut alike: Vec<(usize, usize)> = (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect();
    let separates =
        |g: &[&str], (i, j): (usize, usize)| g.iter().any(|k| params[i].get(k) != params[j].get(k));
    let mut order = Vec::new();
    while !groups.is_empty() {
        let mut best = (0, 0);
        for (idx, g) in groups.iter().enumerate() {
            let count = alike.iter().filter(|&&pair| separates(g, pair)).count();
            if count > best.1 {
                best = (idx, count);
            }
        }
        if best.1 == 0 {
            break;
        }
        let g = groups.remove(best.0);
        alike.retain(|&pair| !separates(&g, pair));
        order.extend(g);
    }
    order.extend(groups.into_iter().flatten());
    order
}

/// The preset being played: its runs one after another.
#[derive(Debug, Clone, PartialEq)]
pub struct Family {
    /// Preset name.
    pub name: String,
    /// Its title.
    pub title: String,
    /// Index of the run now playing.
    pub index: usize,
    /// Runs in the family.
    pub count: usize,
    queue: VecDeque<Params>,
}

impl Family {
    /// The family of `preset`, and the parameters of its first run (the base when it has no
    /// members).
    pub(super) fn start(preset: &Preset) -> (Self, Params) {
        let mut queue: VecDeque<Params> = preset.members.iter().map(|m| m.params.clone()).collect();
        let first = queue.pop_front().unwrap_or_else(|| preset.base.clone());
        let family = Family {
            name: preset.name.clone(),
            title: preset.title.clone(),
            index: 0,
            count: preset.members.len().max(1),
            queue,
        };
        (family, first)
    }

    /// The parameters of the next run, which becomes the one playing; `None` after the last.
    pub(super) fn next_run(&mut self) -> Option<Params> {
        let p = self.queue.pop_front()?;
        self.index += 1;
        Some(p)
    }

    /// Whether the run playing is the last one.
    pub fn is_last(&self) -> bool {
        self.queue.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn labels_name_only_what_differs() {
        let a = Params::default();
        let mut b = a.clone();
        b.set("ratio", "0.5").unwrap();
        let mut c = b.clone();
        c.set("ft", "0.4").unwrap();
        assert_eq!(curve_labels(&[&a, &b]), ["ratio = 0.7", "ratio = 0.5"]);
        assert_eq!(
            curve_labels(&[&a, &c]),
            ["ratio = 0.7, ft = 0.3", "ratio = 0.5, ft = 0.4"]
        );
        assert_eq!(curve_labels(&[&a, &a]), ["", ""]);
        // The key that tells most curves apart comes first, so a label cut short keeps it:
        // three direct Coulomb curves at three ratios beside one element curve.
        let mut d = a.clone();
        d.set("ratio", "0.9").unwrap();
        let mut d2 = a.clone();
        d2.set("ratio", "0.8").unwrap();
        let mut el = d.clone();
        el.set("model", "element").unwrap();
        el.set("law", "sign").unwrap();
        let labels = curve_labels(&[&a, &d, &el, &d2]);
        assert_eq!(labels[0], "ratio = 0.7, model = direct, law = coulomb");
        assert_eq!(labels[2], "ratio = 0.9, model = element, law = sign");
        assert_eq!(labels[3], "ratio = 0.8, model = direct, law = coulomb");
        let fig05 = Preset::load("fig05", &[]).unwrap();
        let ps: Vec<&Params> = fig05.members.iter().map(|m| &m.params).collect();
        assert_eq!(curve_labels(&ps), ["direction = up", "direction = down"]);
        // One name per quantity: a direct-contact curve beside element curves says ft, not
        // ft1 and ft2; an element curve says ft where its two contacts share the force. The
        // forces tell all three apart, the model two: the forces first.
        let mut e = a.clone();
        e.set("model", "element").unwrap();
        e.set("ft", "1.7").unwrap();
        let mut e2 = e.clone();
        e2.set("ft2", "0.5").unwrap();
        assert_eq!(
            curve_labels(&[&a, &e, &e2]),
            [
                "ft = 0.3, model = direct",
                "ft = 1.7, model = element",
                "ft1 = 1.7, ft2 = 0.5, model = element"
            ]
        );
    }
}
