//! Node trees: nodes hold meshes and children; a model is a set of root nodes with a base
//! transform (the original's per-model base position/rotation/scale) and, on top of it, the
//! original's reversible transformations: translate / rotate / scale steps about a local, world
//! or custom origin, accumulated in `Model::transform` and undone together by `clear_transform`.
#![deny(unsafe_code)]

use glam::{DAffine3, DMat4};

#[derive(Clone, Debug, PartialEq)]
pub struct Node {
    pub name: String,
    pub local: DAffine3,
    /// Indices into `Scene::nodes`.
    pub children: Vec<usize>,
    /// Indices into `Scene::meshes`.
    pub meshes: Vec<usize>,
}

impl Node {
    pub fn new(name: impl Into<String>, local: DAffine3) -> Self {
        Self { name: name.into(), local, children: Vec::new(), meshes: Vec::new() }
    }

    pub fn with_meshes(mut self, meshes: Vec<usize>) -> Self {
        self.meshes = meshes;
        self
    }
}

#[derive(Clone, Debug, PartialEq)]
pub struct Model {
    pub name: String,
    /// Indices into `Scene::nodes`.
    pub roots: Vec<usize>,
    pub base: DAffine3,
    /// The reversible transformations applied so far, in world space (identity: none).
    pub transform: DAffine3,
}

/// Where a reversible transformation's rotation and scale are centred.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TransformOrigin {
    /// The model's own origin (where its base and transformations put it).
    Local,
    /// The world origin.
    World,
    /// Any world point.
    Custom(glam::DVec3),
}

impl Model {
    pub fn new(name: impl Into<String>, roots: Vec<usize>) -> Self {
        Self { name: name.into(), roots, base: DAffine3::IDENTITY, transform: DAffine3::IDENTITY }
    }

    /// The transform its root nodes hang from: the reversible transformations after the base.
    pub fn world(&self) -> DAffine3 {
        self.transform * self.base
    }

    /// Applies one reversible step: scale, then rotate, about `origin`, then translate (world
    /// units). Non-finite results are refused (the model keeps its transform).
    pub fn apply_transform(&mut self, origin: TransformOrigin, translation: glam::DVec3, rotation: glam::DQuat, scale: glam::DVec3) -> bool {
        let o = match origin {
            TransformOrigin::Local => self.world().translation,
            TransformOrigin::World => glam::DVec3::ZERO,
            TransformOrigin::Custom(p) => p,
        };
        let step = DAffine3::from_translation(translation + o) * DAffine3::from_quat(rotation) * DAffine3::from_scale(scale) * DAffine3::from_translation(-o);
        let next = step * self.transform;
        let ok = next.is_finite() && next.matrix3.determinant().abs() > 1e-12;
        if ok {
            self.transform = next;
        }
        ok
    }

    /// Undoes every reversible transformation (the base stays).
    pub fn clear_transform(&mut self) {
        self.transform = DAffine3::IDENTITY;
    }
}

/// Upper bound on visited node instances (a DAG can share subtrees exponentially).
pub const MAX_NODE_VISITS: usize = 1 << 22;

/// Problems found while walking a node graph; the walk skips the offending edge and goes on.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum WalkIssue {
    /// `node` is its own ancestor via `parent`.
    Cycle { parent: Option<usize>, node: usize },
    /// A child or root index that is not a node.
    BadIndex { parent: Option<usize>, index: usize },
    /// More than [`MAX_NODE_VISITS`] node instances.
    TooManyVisits,
}

/// Depth-first walk from `roots` with world transforms, iterative (no recursion, so deep trees
/// cannot overflow the stack). Cycles and bad indices are reported through `issues` and skipped.
/// Calls `visit(node_index, world)` once per reached node instance.
pub fn walk_nodes(
    nodes: &[Node],
    roots: &[usize],
    base: DMat4,
    mut visit: impl FnMut(usize, &DMat4),
    issues: &mut Vec<WalkIssue>,
) {
    // (node, parent, parent world, depth)
    let mut stack: Vec<(usize, Option<usize>, DMat4, usize)> = roots.iter().rev().map(|&r| (r, None, base, 0)).collect();
    let mut path: Vec<usize> = Vec::new();
    let mut on_path = vec![false; nodes.len()];
    let mut visits = 0usize;
    while let Some((n, parent, parent_world, depth)) = stack.pop() {
        while path.len() > depth {
            if let Some(x) = path.pop() {
                on_path[x] = false;
            }
        }
        let Some(node) = nodes.get(n) else {
            issues.push(WalkIssue::BadIndex { parent, index: n });
            continue;
        };
        if on_path[n] {
            issues.push(WalkIssue::Cycle { parent, node: n });
            continue;
        }
        visits += 1;
        if visits > MAX_NODE_VISITS {
            issues.push(WalkIssue::TooManyVisits);
            return;
        }
        let world = parent_world * DMat4::from(node.local);
        visit(n, &world);
        path.push(n);
        on_path[n] = true;
        for &c in node.children.iter().rev() {
            stack.push((c, Some(n), world, depth + 1));
        }
    }
}

/// First cycle in the graph reachable from any node, if any (for loaders that reject cycles).
pub fn find_cycle(nodes: &[Node]) -> Option<WalkIssue> {
    // Colour-based iterative DFS over all nodes, O(nodes + edges).
    let mut state = vec![0u8; nodes.len()]; // 0 new, 1 on stack, 2 done
    for start in 0..nodes.len() {
        if state[start] != 0 {
            continue;
        }
        let mut stack: Vec<(usize, usize)> = vec![(start, 0)];
        state[start] = 1;
        while let Some(&mut (n, ref mut next)) = stack.last_mut() {
            if let Some(&c) = nodes[n].children.get(*next) {
                *next += 1;
                match state.get(c) {
                    None => {}
                    Some(0) => {
                        state[c] = 1;
                        stack.push((c, 0));
                    }
                    Some(1) => return Some(WalkIssue::Cycle { parent: Some(n), node: c }),
                    _ => {}
                }
            } else {
                state[n] = 2;
                stack.pop();
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::DVec3;

    #[test]
    fn walk_transforms_and_cycles() {
        let t = |x: f64| DAffine3::from_translation(DVec3::new(x, 0.0, 0.0));
        let mut nodes = vec![Node::new("a", t(1.0)), Node::new("b", t(2.0)), Node::new("c", t(4.0))];
        nodes[0].children = vec![1, 7];
        nodes[1].children = vec![2];
        nodes[2].children = vec![0, 1]; // cycle back to a and b
        let mut seen = Vec::new();
        let mut issues = Vec::new();
        walk_nodes(&nodes, &[0], DMat4::IDENTITY, |n, w| seen.push((n, w.w_axis.x)), &mut issues);
        assert_eq!(seen, vec![(0, 1.0), (1, 3.0), (2, 7.0)]);
        assert_eq!(issues.len(), 3, "{issues:?}");
        assert!(find_cycle(&nodes).is_some());
        nodes[2].children.clear();
        assert!(find_cycle(&nodes).is_none());
        // shared subtree (DAG) is visited twice, not a cycle
        nodes[0].children = vec![1, 2];
        let mut count = 0;
        issues.clear();
        walk_nodes(&nodes, &[0], DMat4::IDENTITY, |_, _| count += 1, &mut issues);
        assert_eq!((count, issues.len()), (4, 0));
    }

    #[test]
    fn deep_chain_no_overflow() {
        let n = 200_000;
        let mut nodes: Vec<Node> = (0..n).map(|i| Node::new(format!("{i}"), DAffine3::IDENTITY)).collect();
        for i in 0..n - 1 {
            nodes[i].children.push(i + 1);
        }
        nodes[n - 1].children.push(0);
        let mut count = 0;
        let mut issues = Vec::new();
        assert!(find_cycle(&nodes).is_some());
        walk_nodes(&nodes, &[0], DMat4::IDENTITY, |_, _| count += 1, &mut issues);
        assert_eq!(count, n);
        assert_eq!(issues, vec![WalkIssue::Cycle { parent: Some(n - 1), node: 0 }]);
    }
}

#[cfg(test)]
mod transform_tests {
    use super::*;
    use glam::{DQuat, DVec3};

    #[test]
    fn reversible_transforms_about_each_origin_and_clear() {
        let mut m = Model::new("m", vec![]);
        m.base = DAffine3::from_translation(DVec3::new(5.0, 0.0, 0.0));
        let quarter = DQuat::from_rotation_y(std::f64::consts::FRAC_PI_2);
        // About its own origin: it turns in place.
        assert!(m.apply_transform(TransformOrigin::Local, DVec3::ZERO, quarter, DVec3::ONE));
        assert!((m.world().translation - DVec3::new(5.0, 0.0, 0.0)).length() < 1e-12);
        assert!((m.world().transform_vector3(DVec3::X) - DVec3::new(0.0, 0.0, -1.0)).length() < 1e-12);
        // About the world origin: it swings round it (x = 5 goes to z = -5).
        m.clear_transform();
        m.apply_transform(TransformOrigin::World, DVec3::ZERO, quarter, DVec3::ONE);
        assert!((m.world().translation - DVec3::new(0.0, 0.0, -5.0)).length() < 1e-12, "{}", m.world().translation);
        // Scale 2 about a custom point at x = 4: the origin at x = 5 goes to x = 6; then a move.
        m.clear_transform();
        m.apply_transform(TransformOrigin::Custom(DVec3::new(4.0, 0.0, 0.0)), DVec3::new(0.0, 1.0, 0.0), DQuat::IDENTITY, DVec3::splat(2.0));
        assert!((m.world().translation - DVec3::new(6.0, 1.0, 0.0)).length() < 1e-12, "{}", m.world().translation);
        // Clear returns to the base exactly; a zero scale is refused.
        m.clear_transform();
        assert_eq!(m.world(), m.base);
        assert!(!m.apply_transform(TransformOrigin::Local, DVec3::ZERO, DQuat::IDENTITY, DVec3::ZERO));
        assert_eq!(m.world(), m.base);
    }
}
