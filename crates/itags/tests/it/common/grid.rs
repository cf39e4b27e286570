//! Grid planning on an occupancy grid, as a reference for the polygon
//! planners: which cells a disc may stand at, their connected parts, and
//! 8-connected shortest paths (Dijkstra). Shared by tests/it/world/ros.rs and
//! benches/maps.rs.

#![allow(dead_code)] // each user takes what it needs

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use itags::geometry::Point;
use itags::world::ros::{OccupancyGrid, UnknownCells};

/// The cells whose centre is at least `reach` from every blocked cell and
/// from the grid's edge (row-major from the bottom). With `reach` the
/// radius plus 1.5 cells, the segment between two such cells that are
/// 8-neighbours keeps the radius from the obstacle polygons, which may lie
/// up to half a cell beyond the cells.
pub fn clear_cells(grid: &OccupancyGrid, unknown: UnknownCells, reach: f64) -> Vec<bool> {
    let (w, h, res) = (grid.width, grid.height, grid.resolution);
    let blocked = grid.blocked(unknown);
    // Per row, the distance in cells from each cell to the nearest blocked
    // cell of that row (a large number when none).
    let far = (w + h) as i64;
    let mut along = vec![far; w * h];
    for r in 0..h {
        let row = &blocked[r * w..(r + 1) * w];
        let out = &mut along[r * w..(r + 1) * w];
        let mut last = -far;
        for c in 0..w {
            if row[c] {
                last = c as i64;
            }
            out[c] = c as i64 - last;
        }
        let mut next = 2 * far;
        for c in (0..w).rev() {
            if row[c] {
                next = c as i64;
            }
            out[c] = out[c].min(next - c as i64);
        }
    }
    let k = (reach / res).ceil() as i64 + 1;
    let mut clear = vec![false; w * h];
    for r in 0..h as i64 {
        for c in 0..w as i64 {
            let (cx, cy) = ((c as f64 + 0.5) * res, (r as f64 + 0.5) * res);
            let edge = cx.min(cy).min(w as f64 * res - cx).min(h as f64 * res - cy);
            if edge < reach {
                continue;
            }
            let mut ok = true;
            for rr in (r - k).max(0)..(r + k + 1).min(h as i64) {
                let dx = along[rr as usize * w + c as usize];
                if dx >= far {
                    continue;
                }
                let gx = (dx as f64 - 0.5).max(0.0) * res;
                let gy = ((rr - r).abs() as f64 - 0.5).max(0.0) * res;
                if gx.hypot(gy) < reach {
                    ok = false;
                    break;
                }
            }
            clear[r as usize * w + c as usize] = ok;
        }
    }
    clear
}

/// The centre of cell `i` (row-major from the bottom).
pub fn centre(grid: &OccupancyGrid, i: usize) -> Point {
    let (c, r) = (i % grid.width, i / grid.width);
    Point::new(
        grid.origin.x + (c as f64 + 0.5) * grid.resolution,
        grid.origin.y + (r as f64 + 0.5) * grid.resolution,
    )
}

/// The 8-neighbours of cell `i` with the length of the step to each.
fn neighbours(w: usize, h: usize, res: f64, i: usize) -> impl Iterator<Item = (usize, f64)> {
    let (c, r) = ((i % w) as i64, (i / w) as i64);
    let diagonal = res * std::f64::consts::SQRT_2;
    [
        (-1, -1),
        (0, -1),
        (1, -1),
        (-1, 0),
        (1, 0),
        (-1, 1),
        (0, 1),
        (1, 1),
    ]
    .into_iter()
    .filter_map(move |(dc, dr): (i64, i64)| {
        let (nc, nr) = (c + dc, r + dr);
        (nc >= 0 && nr >= 0 && nc < w as i64 && nr < h as i64).then(|| {
            let step = if dc != 0 && dr != 0 { diagonal } else { res };
            (nr as usize * w + nc as usize, step)
        })
    })
}

/// The largest 8-connected set of clear cells.
pub fn largest_part(grid: &OccupancyGrid, clear: &[bool]) -> Vec<usize> {
    let (w, h) = (grid.width, grid.height);
    let mut seen = vec![false; w * h];
    let mut best = Vec::new();
    for s in 0..w * h {
        if !clear[s] || seen[s] {
            continue;
        }
        seen[s] = true;
        let mut part = vec![s];
        let mut k = 0;
        while k < part.len() {
            let i = part[k];
            k += 1;
            for (j, _) in neighbours(w, h, 1.0, i) {
                if clear[j] && !seen[j] {
                    seen[j] = true;
                    part.push(j);
                }
            }
        }
        if part.len() > best.len() {
            best = part;
        }
    }
    best
}

/// 8-connected shortest path lengths over clear cells from cell `from`
/// (infinite where unreachable), and each cell's predecessor.
pub fn dijkstra(grid: &OccupancyGrid, clear: &[bool], from: usize) -> (Vec<f64>, Vec<usize>) {
    let (w, h, res) = (grid.width, grid.height, grid.resolution);
    let mut dist = vec![f64::INFINITY; w * h];
    let mut parent = vec![usize::MAX; w * h];
    let mut heap = BinaryHeap::new();
    dist[from] = 0.0;
    heap.push((Reverse(0u64), from));
    while let Some((Reverse(d), i)) = heap.pop() {
        let d = f64::from_bits(d);
        if d > dist[i] {
            continue;
        }
        for (j, step) in neighbours(w, h, res, i) {
            if clear[j] && d + step < dist[j] {
                dist[j] = d + step;
                parent[j] = i;
                heap.push((Reverse((d + step).to_bits()), j));
            }
        }
    }
    (dist, parent)
}
