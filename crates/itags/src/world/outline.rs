//! The blocked cells of a grid as simple polygons, for the polygon-based
//! free space: outlines of 4-connected components, split until no piece
//! has a hole, then simplified by at most half a cell.
//!
//! Coordinates are in half cells (doubled lattice coordinates, y up): cell
//! (c, r) of row r from the bottom is the square from (2c, 2r) to
//! (2c + 2, 2r + 2). Everything is integer, so pieces that share a cut
//! share its end points exactly.
//!
//! A component's outer outline is traced with the component on the left;
//! where two of its cells touch only at a corner it turns to stay with the
//! cell it follows (4-connectivity). A component whose outline does not
//! take every boundary edge (it has holes) or passes a corner twice is cut
//! in two across the middle of its bounding box, and each 4-connected part
//! of either half is traced again; a single row of cells is always simple.
//!
//! Simplification (Douglas-Peucker) keeps every point of the traced outline
//! within half a cell of the result. It may keep the outline's corners and
//! the midpoints of its unit edges: a staircase of cells becomes a straight
//! line through the midpoints of its steps, while a corner between two
//! turns of the same sense (a rectangle's) or between two edges at least two
//! cells long stays sharp. Edges that face another piece (a cut) or the
//! grid's border are never moved, so pieces stay joined and nothing opens
//! along the border. A ring that simplification would make non-simple is
//! kept as traced.

use std::collections::VecDeque;

use rstar::{AABB, RTree, RTreeObject};

/// A point in half cells.
pub(super) type HalfPoint = (i64, i64);

/// Unit steps east, north, west, south (counter-clockwise order).
const STEPS: [(i64, i64); 4] = [(1, 0), (0, 1), (-1, 0), (0, -1)];

/// The tolerance of simplification, in half cells: half a cell.
const TOLERANCE: f64 = 1.0;

/// The obstacle rings of the `blocked` cells (row-major from the bottom
/// row), in half cells, counter-clockwise, ordered by their lowest, then
/// leftmost, cell. Unsimplified they cover exactly the blocked cells.
pub(super) fn outlines(
    width: usize,
    height: usize,
    blocked: &[bool],
    simplify: bool,
) -> Vec<Vec<HalfPoint>> {
    let mut grid = Pieces {
        width,
        height,
        blocked,
        label: vec![0; width * height],
        next: 1,
    };
    let mut work: Vec<Vec<u32>> = Vec::new();
    for (i, &b) in blocked.iter().enumerate() {
        if b && grid.label[i] == 0 {
            let label = grid.fresh();
            work.push(grid.flood(i as u32, label, |_| true, 0));
        }
    }
    let mut rings: Vec<(u32, Vec<HalfPoint>)> = Vec::new();
    while let Some(cells) = work.pop() {
        match grid.trace(&cells) {
            Some(trace) => {
                let first = *cells.iter().min().expect("pieces are not empty");
                let ring = if simplify {
                    simplified(&trace)
                } else {
                    corners(&trace)
                };
                rings.push((first, ring));
            }
            None => work.extend(grid.split(&cells)),
        }
    }
    rings.sort_by_key(|r| r.0);
    rings.into_iter().map(|r| r.1).collect()
}

/// The labelling of blocked cells into pieces, each simple once traced.
struct Pieces<'a> {
    width: usize,
    height: usize,
    blocked: &'a [bool],
    /// The piece of each cell (0: not blocked).
    label: Vec<u32>,
    next: u32,
}

/// One step of a traced outline: from `at`, one cell in direction `dir`,
/// and whether the edge faces something that must not move (another piece,
/// the grid's border) rather than a free cell.
#[derive(Clone, Copy)]
struct Step {
    at: (i64, i64),
    dir: usize,
    fixed: bool,
}

impl Pieces<'_> {
    fn fresh(&mut self) -> u32 {
        self.next += 1;
        self.next - 1
    }

    /// The piece of cell (c, r), 0 outside the grid.
    fn piece(&self, c: i64, r: i64) -> u32 {
        if c < 0 || r < 0 || c >= self.width as i64 || r >= self.height as i64 {
            return 0;
        }
        self.label[r as usize * self.width + c as usize]
    }

    fn is_blocked(&self, c: i64, r: i64) -> bool {
        c >= 0
            && r >= 0
            && c < self.width as i64
            && r < self.height as i64
            && self.blocked[r as usize * self.width + c as usize]
    }

    /// Labels `label` on every cell 4-connected to `start` through cells of
    /// piece `from` that `keep` accepts; returns them.
    fn flood(&mut self, start: u32, label: u32, keep: impl Fn(u32) -> bool, from: u32) -> Vec<u32> {
        let w = self.width as u32;
        let same = |s: &Self, i: u32| {
            if from == 0 {
                s.blocked[i as usize] && s.label[i as usize] == 0
            } else {
                s.label[i as usize] == from && keep(i)
            }
        };
        let mut cells = vec![start];
        self.label[start as usize] = label;
        let mut queue = VecDeque::from([start]);
        while let Some(i) = queue.pop_front() {
            let (c, r) = (i % w, i / w);
            let mut near = [None; 4];
            if c > 0 {
                near[0] = Some(i - 1);
            }
            if c + 1 < w {
                near[1] = Some(i + 1);
            }
            if r > 0 {
                near[2] = Some(i - w);
            }
            if (r + 1) < self.height as u32 {
                near[3] = Some(i + w);
            }
            for j in near.into_iter().flatten() {
                if same(self, j) {
                    self.label[j as usize] = label;
                    cells.push(j);
                    queue.push_back(j);
                }
            }
        }
        cells
    }

    /// The outer outline of a piece, counter-clockwise from the lower-left
    /// corner of its lowest, leftmost cell; None when the piece has a hole
    /// or its outline passes a corner twice.
    fn trace(&self, cells: &[u32]) -> Option<Vec<Step>> {
        let w = self.width as u32;
        let first = *cells.iter().min()?;
        let label = self.label[first as usize];
        let inside = |c: i64, r: i64| self.piece(c, r) == label;
        let boundary: usize = cells
            .iter()
            .map(|&i| {
                let (c, r) = ((i % w) as i64, (i / w) as i64);
                [(1, 0), (-1, 0), (0, 1), (0, -1)]
                    .iter()
                    .filter(|(dc, dr)| !inside(c + dc, r + dr))
                    .count()
            })
            .sum();
        let start = ((first % w) as i64, (first / w) as i64);
        let (mut at, mut dir) = (start, 0usize);
        let mut steps = Vec::new();
        let mut saddles = Vec::new();
        loop {
            let (c, r) = right_cell(at, dir);
            steps.push(Step {
                at,
                dir,
                fixed: self.is_blocked(c, r) || self.piece_outside(c, r),
            });
            at = (at.0 + STEPS[dir].0, at.1 + STEPS[dir].1);
            let (front_left, front_right) = front_cells(at, dir);
            let (fl, fr) = (
                inside(front_left.0, front_left.1),
                inside(front_right.0, front_right.1),
            );
            if !fl && fr {
                saddles.push(at);
            }
            dir = if !fl {
                (dir + 1) % 4
            } else if fr {
                (dir + 3) % 4
            } else {
                dir
            };
            if at == start && dir == 0 {
                break;
            }
            if steps.len() > boundary {
                return None;
            }
        }
        saddles.sort_unstable();
        let repeated = saddles.windows(2).any(|p| p[0] == p[1]);
        (steps.len() == boundary && !repeated).then_some(steps)
    }

    /// Whether cell (c, r) lies outside the grid.
    fn piece_outside(&self, c: i64, r: i64) -> bool {
        c < 0 || r < 0 || c >= self.width as i64 || r >= self.height as i64
    }

    /// Cuts a piece across the middle of its bounding box (the longer way)
    /// and labels each 4-connected part of either half as a new piece.
    fn split(&mut self, cells: &[u32]) -> Vec<Vec<u32>> {
        let w = self.width as u32;
        let (mut c0, mut c1, mut r0, mut r1) = (u32::MAX, 0, u32::MAX, 0);
        for &i in cells {
            let (c, r) = (i % w, i / w);
            (c0, c1, r0, r1) = (c0.min(c), c1.max(c), r0.min(r), r1.max(r));
        }
        let by_column = c1 - c0 >= r1 - r0;
        let cut = if by_column {
            (c0 + c1).div_ceil(2)
        } else {
            (r0 + r1).div_ceil(2)
        };
        let side = move |i: u32| {
            if by_column {
                i % w >= cut
            } else {
                i / w >= cut
            }
        };
        let old = self.label[cells[0] as usize];
        let mut parts = Vec::new();
        for &i in cells {
            if self.label[i as usize] == old {
                let label = self.fresh();
                let s = side(i);
                parts.push(self.flood(i, label, |j| side(j) == s, old));
            }
        }
        parts
    }
}

/// The cell on the right of the unit edge from `at` in direction `dir`.
fn right_cell(at: (i64, i64), dir: usize) -> (i64, i64) {
    let (x, y) = at;
    match dir {
        0 => (x, y - 1),
        1 => (x, y),
        2 => (x - 1, y),
        _ => (x - 1, y - 1),
    }
}

/// The cells ahead on the left and on the right of a walk arriving at
/// vertex `at` in direction `dir`.
fn front_cells(at: (i64, i64), dir: usize) -> ((i64, i64), (i64, i64)) {
    let (x, y) = at;
    match dir {
        0 => ((x, y), (x, y - 1)),
        1 => ((x - 1, y), (x, y)),
        2 => ((x - 1, y - 1), (x - 1, y)),
        _ => ((x, y - 1), (x - 1, y - 1)),
    }
}

/// The corners of a traced outline (where it turns), in half cells.
fn corners(steps: &[Step]) -> Vec<HalfPoint> {
    let n = steps.len();
    (0..n)
        .filter(|&i| steps[i].dir != steps[(i + n - 1) % n].dir)
        .map(|i| (2 * steps[i].at.0, 2 * steps[i].at.1))
        .collect()
}

/// What simplification may do with a point of the outline.
#[derive(Clone, Copy, PartialEq)]
enum Role {
    /// Must stay: the end of an edge that must not move.
    Pinned,
    /// May stay: a midpoint of an edge facing a free cell, or a sharp corner.
    Eligible,
    /// Goes: a corner of a staircase, a point inside a straight edge.
    Dropped,
}

/// The traced outline simplified by at most half a cell (see the module
/// documentation); as traced when simplifying would break it.
fn simplified(steps: &[Step]) -> Vec<HalfPoint> {
    let n = steps.len();
    // Every vertex (even index) and unit-edge midpoint (odd index).
    let points: Vec<HalfPoint> = steps
        .iter()
        .flat_map(|s| {
            let (dx, dy) = STEPS[s.dir];
            let v = (2 * s.at.0, 2 * s.at.1);
            [v, (v.0 + dx, v.1 + dy)]
        })
        .collect();
    let roles = roles(steps);
    let pinned: Vec<usize> = (0..2 * n).filter(|&k| roles[k] == Role::Pinned).collect();
    let mut keep = vec![false; 2 * n];
    let sections: Vec<(usize, usize)> = match pinned.len() {
        0 => {
            let a = (0..2 * n)
                .find(|&k| roles[k] == Role::Eligible)
                .unwrap_or(0);
            let far = |k: &usize| squared(points[*k], points[a]);
            let b = (0..2 * n)
                .filter(|&k| roles[k] == Role::Eligible)
                .max_by_key(far)
                .unwrap_or(n);
            vec![(a, b), (b, a)]
        }
        1 => vec![(pinned[0], pinned[0])],
        _ => (0..pinned.len())
            .map(|i| (pinned[i], pinned[(i + 1) % pinned.len()]))
            .collect(),
    };
    for (a, b) in sections {
        douglas_peucker(&points, &roles, a, b, &mut keep);
    }
    let ring: Vec<HalfPoint> = (0..2 * n).filter(|&k| keep[k]).map(|k| points[k]).collect();
    if ring.len() >= 3 && twice_area(&ring) != 0 && is_simple(&ring) {
        ring
    } else {
        corners(steps)
    }
}

/// The role of every point of the outline (vertices at even indices,
/// midpoints at odd ones).
fn roles(steps: &[Step]) -> Vec<Role> {
    let n = steps.len();
    let turning: Vec<usize> = (0..n)
        .filter(|&i| steps[i].dir != steps[(i + n - 1) % n].dir)
        .collect();
    // Whether the outline turns left (counter-clockwise) at vertex i.
    let left = |i: usize| steps[i].dir == (steps[(i + n - 1) % n].dir + 1) % 4;
    let mut roles = vec![Role::Dropped; 2 * n];
    for i in 0..n {
        let before = steps[(i + n - 1) % n];
        if !steps[i].fixed {
            roles[2 * i + 1] = Role::Eligible;
        }
        let turns = steps[i].dir != before.dir;
        if (steps[i].fixed || before.fixed) && (turns || steps[i].fixed != before.fixed) {
            roles[2 * i] = Role::Pinned;
        }
    }
    let t = turning.len();
    for (k, &i) in turning.iter().enumerate() {
        if roles[2 * i] == Role::Pinned {
            continue;
        }
        let (prev, next) = (turning[(k + t - 1) % t], turning[(k + 1) % t]);
        let run_in = (i + n - prev) % n;
        let run_out = (next + n - i) % n;
        let same_sense = left(prev) == left(i) || left(next) == left(i);
        if same_sense || (run_in >= 2 && run_out >= 2) {
            roles[2 * i] = Role::Eligible;
        }
    }
    roles
}

/// Douglas-Peucker over the cyclic section `a` to `b` of `points`: marks
/// the points kept, always the two ends; a point goes only when every
/// outline point between its kept neighbours lies within [`TOLERANCE`] of
/// the segment joining them, and only eligible points are kept besides the
/// ends.
fn douglas_peucker(points: &[HalfPoint], roles: &[Role], a: usize, b: usize, keep: &mut [bool]) {
    let n = points.len();
    keep[a] = true;
    keep[b] = true;
    let mut stack = vec![(a, b)];
    while let Some((i, j)) = stack.pop() {
        let len = (j + n - i) % n;
        let len = if len == 0 { n } else { len };
        let (mut worst, mut split) = (0.0f64, None);
        let mut too_far = false;
        for step in 1..len {
            let k = (i + step) % n;
            let d = segment_distance2(points[k], points[i], points[j]);
            if d > TOLERANCE * TOLERANCE {
                too_far = true;
            }
            if roles[k] != Role::Dropped && d > worst {
                (worst, split) = (d, Some(k));
            }
        }
        if !too_far {
            continue;
        }
        match split {
            Some(k) => {
                keep[k] = true;
                stack.push((k, j));
                stack.push((i, k));
            }
            // Unreachable in practice (eligible points sit between any two
            // points farther apart than a corner); keep the section whole.
            None => (1..len).for_each(|step| keep[(i + step) % n] = true),
        }
    }
}

fn squared(p: HalfPoint, q: HalfPoint) -> i64 {
    (p.0 - q.0).pow(2) + (p.1 - q.1).pow(2)
}

/// The squared distance from `p` to the segment a-b.
fn segment_distance2(p: HalfPoint, a: HalfPoint, b: HalfPoint) -> f64 {
    let (px, py) = ((p.0 - a.0) as f64, (p.1 - a.1) as f64);
    let (bx, by) = ((b.0 - a.0) as f64, (b.1 - a.1) as f64);
    let len2 = bx * bx + by * by;
    let t = if len2 == 0.0 {
        0.0
    } else {
        ((px * bx + py * by) / len2).clamp(0.0, 1.0)
    };
    (px - t * bx).powi(2) + (py - t * by).powi(2)
}

fn twice_area(ring: &[HalfPoint]) -> i64 {
    let n = ring.len();
    (0..n)
        .map(|i| {
            let (a, b) = (ring[i], ring[(i + 1) % n]);
            a.0 * b.1 - b.0 * a.1
        })
        .sum()
}

fn orient(a: HalfPoint, b: HalfPoint, c: HalfPoint) -> i64 {
    (b.0 - a.0) * (c.1 - a.1) - (b.1 - a.1) * (c.0 - a.0)
}

/// Whether c lies within the bounding box of a-b (for collinear points).
fn within(a: HalfPoint, b: HalfPoint, c: HalfPoint) -> bool {
    c.0 >= a.0.min(b.0) && c.0 <= a.0.max(b.0) && c.1 >= a.1.min(b.1) && c.1 <= a.1.max(b.1)
}

/// Whether the closed segments a-b and c-d meet (exact).
fn meet(a: HalfPoint, b: HalfPoint, c: HalfPoint, d: HalfPoint) -> bool {
    let (d1, d2) = (orient(c, d, a), orient(c, d, b));
    let (d3, d4) = (orient(a, b, c), orient(a, b, d));
    if d1.signum() * d2.signum() < 0 && d3.signum() * d4.signum() < 0 {
        return true;
    }
    (d1 == 0 && within(c, d, a))
        || (d2 == 0 && within(c, d, b))
        || (d3 == 0 && within(a, b, c))
        || (d4 == 0 && within(a, b, d))
}

/// An edge of a ring in an R-tree.
struct Edge {
    envelope: AABB<[f64; 2]>,
    index: usize,
}

impl RTreeObject for Edge {
    type Envelope = AABB<[f64; 2]>;
    fn envelope(&self) -> Self::Envelope {
        self.envelope
    }
}

/// Whether a ring of distinct points is simple: no two edges meet except
/// consecutive ones at their shared point, and those do not fold back.
/// O(n log n) for rings whose edges are short next to the whole.
fn is_simple(ring: &[HalfPoint]) -> bool {
    let n = ring.len();
    let mut sorted = ring.to_vec();
    sorted.sort_unstable();
    if sorted.windows(2).any(|p| p[0] == p[1]) {
        return false;
    }
    let edge = |i: usize| (ring[i], ring[(i + 1) % n]);
    let envelope = |i: usize| {
        let (a, b) = edge(i);
        AABB::from_corners([a.0 as f64, a.1 as f64], [b.0 as f64, b.1 as f64])
    };
    let tree = RTree::bulk_load(
        (0..n)
            .map(|index| Edge {
                envelope: envelope(index),
                index,
            })
            .collect(),
    );
    for i in 0..n {
        let (a, b) = edge(i);
        for other in tree.locate_in_envelope_intersecting(&envelope(i)) {
            let j = other.index;
            if j <= i {
                continue;
            }
            let (c, d) = edge(j);
            let bad = if j == i + 1 {
                orient(a, b, d) == 0 && (d.0 - b.0) * (a.0 - b.0) + (d.1 - b.1) * (a.1 - b.1) > 0
            } else if i == 0 && j == n - 1 {
                orient(a, b, c) == 0 && (c.0 - a.0) * (b.0 - a.0) + (c.1 - a.1) * (b.1 - a.1) > 0
            } else {
                meet(a, b, c, d)
            };
            if bad {
                return false;
            }
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A grid from text rows, top row first: `#` blocked.
    fn grid(rows: &[&str]) -> (usize, usize, Vec<bool>) {
        let (w, h) = (rows[0].len(), rows.len());
        let mut blocked = vec![false; w * h];
        for (j, row) in rows.iter().enumerate() {
            for (i, ch) in row.chars().enumerate() {
                blocked[(h - 1 - j) * w + i] = ch == '#';
            }
        }
        (w, h, blocked)
    }

    #[test]
    fn a_rectangle_is_its_four_corners() {
        let (w, h, b) = grid(&["....", ".##.", ".##.", "...."]);
        for simplify in [false, true] {
            let rings = outlines(w, h, &b, simplify);
            assert_eq!(rings, vec![vec![(2, 2), (6, 2), (6, 6), (2, 6)]]);
        }
    }

    #[test]
    fn a_ring_of_cells_is_cut_into_pieces_without_holes() {
        let (w, h, b) = grid(&["#####", "#...#", "#...#", "#####"]);
        let rings = outlines(w, h, &b, false);
        assert!(rings.len() >= 2, "{rings:?}");
        let area: i64 = rings.iter().map(|r| twice_area(r)).sum();
        assert_eq!(area / 8, 14, "the 14 cells, in half cells squared times 2");
    }

    #[test]
    fn cells_touching_at_a_corner_are_separate() {
        let (w, h, b) = grid(&["#.", ".#"]);
        assert_eq!(outlines(w, h, &b, false).len(), 2);
    }

    #[test]
    fn a_staircase_becomes_a_line_within_half_a_cell() {
        // A right triangle whose hypotenuse is a 45-degree staircase of ten
        // steps, away from the border.
        let rows: Vec<String> = (0..12)
            .map(|j| {
                (0..13)
                    .map(|i| {
                        if 1 <= i && i <= j && j <= 10 {
                            '#'
                        } else {
                            '.'
                        }
                    })
                    .collect()
            })
            .collect();
        let rows: Vec<&str> = rows.iter().map(String::as_str).collect();
        let (w, h, b) = grid(&rows);
        let traced = outlines(w, h, &b, false);
        let simple = outlines(w, h, &b, true);
        assert_eq!(traced[0].len(), 22, "{:?}", traced[0]);
        assert!(simple[0].len() <= 7, "{:?}", simple[0]);
        assert!(is_simple(&simple[0]));
    }
}
