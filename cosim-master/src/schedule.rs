//! The order in which connections are propagated at a communication point,
//! and detection of algebraic loops.
//!
//! Nodes are the connections. Connection `a` (… → X.u) must be propagated
//! before connection `b` (X.y → …) when X's output `y` depends directly on
//! its input `u` (ModelStructure `dependencies`; a missing attribute means
//! "depends on every input"). A topological sort of that graph gives an order
//! in which every output is read only after all inputs it depends on were
//! set. Among connections that are ready at the same time, the one written
//! first in the system file goes first, so the order is deterministic.
//! A cycle is an algebraic loop (direct feedthrough all the way round).

use std::cmp::Reverse;
use std::collections::BinaryHeap;

use crate::error::Error;
use crate::system::{Link, Port, System};

/// Computes the propagation order of `links` (indices into `links`).
///
/// `depends_on(output)` lists the input variables (of the same component)
/// that `output` depends on directly; `name(port)` names a port in messages.
pub fn propagation_order(
    links: &[Link],
    depends_on: impl Fn(Port) -> Vec<usize>,
    name: impl Fn(Port) -> String,
) -> Result<Vec<usize>, Error> {
    let n = links.len();
    // successors[a] = connections that must come after a.
    let mut successors: Vec<Vec<usize>> = vec![Vec::new(); n];
    let mut indegree = vec![0usize; n];
    for (b, lb) in links.iter().enumerate() {
        let deps = depends_on(lb.from);
        for (a, la) in links.iter().enumerate() {
            if la.to.component == lb.from.component && deps.contains(&la.to.variable) {
                successors[a].push(b);
                indegree[b] += 1;
            }
        }
    }
    let mut ready: BinaryHeap<Reverse<usize>> =
        (0..n).filter(|&i| indegree[i] == 0).map(Reverse).collect();
    let mut order = Vec::with_capacity(n);
    while let Some(Reverse(a)) = ready.pop() {
        order.push(a);
        for &b in &successors[a] {
            indegree[b] -= 1;
            if indegree[b] == 0 {
                ready.push(Reverse(b));
            }
        }
    }
    if order.len() == n {
        return Ok(order);
    }
    let remaining: Vec<bool> = indegree.iter().map(|&d| d > 0).collect();
    let cycle = find_cycle(&successors, &remaining);
    // Write the loop as the chain of variables it passes through:
    // out -> in (connection), in ~> out (feedthrough inside a component), ...
    let mut chain: Vec<String> = Vec::new();
    for &c in &cycle {
        chain.push(name(links[c].from));
        chain.push(name(links[c].to));
    }
    if let Some(&first) = cycle.first() {
        chain.push(name(links[first].from));
    }
    Err(Error::System(format!(
        "algebraic loop: {} (each output depends directly on the input before it); break it with a component whose output does not depend on its inputs (ModelStructure dependencies=\"\"), or run with --algorithm jacobi",
        chain.join(" -> ")
    )))
}

/// One cycle among the nodes flagged in `remaining`, as a list of nodes in
/// forward order.
///
/// After Kahn's algorithm stops, every remaining node still has a remaining
/// predecessor, so walking backwards from any of them must revisit a node;
/// the walk between the two visits is a cycle.
fn find_cycle(successors: &[Vec<usize>], remaining: &[bool]) -> Vec<usize> {
    let n = successors.len();
    let mut predecessor = vec![usize::MAX; n];
    for a in 0..n {
        for &b in &successors[a] {
            if remaining[a] && remaining[b] && predecessor[b] == usize::MAX {
                predecessor[b] = a;
            }
        }
    }
    let Some(start) = remaining.iter().position(|&r| r) else {
        return Vec::new();
    };
    let mut seen_at = vec![usize::MAX; n];
    let mut path = Vec::new();
    let mut node = start;
    while seen_at[node] == usize::MAX && node != usize::MAX {
        seen_at[node] = path.len();
        path.push(node);
        node = predecessor[node];
        if node == usize::MAX {
            return Vec::new();
        }
    }
    let mut cycle = path[seen_at[node]..].to_vec();
    cycle.reverse();
    // Start the report at the connection written first in the file.
    if let Some(first) = cycle
        .iter()
        .enumerate()
        .min_by_key(|(_, c)| **c)
        .map(|(i, _)| i)
    {
        cycle.rotate_left(first);
    }
    cycle
}

impl System {
    /// The propagation order of [`System::links`] from the FMUs' declared
    /// output dependencies, or an algebraic-loop error naming the variables.
    pub fn propagation_order(&self) -> Result<Vec<usize>, Error> {
        propagation_order(
            &self.links,
            |p| {
                self.components[p.component]
                    .fmu
                    .description()
                    .input_dependencies(p.variable)
            },
            |p| self.port_name(p),
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn port(component: usize, variable: usize) -> Port {
        Port {
            component,
            variable,
        }
    }
    fn link(a: (usize, usize), b: (usize, usize)) -> Link {
        Link {
            conversion: crate::system::Conversion::IDENTITY,
            from: port(a.0, a.1),
            to: port(b.0, b.1),
        }
    }
    fn name(p: Port) -> String {
        format!("c{}.v{}", p.component, p.variable)
    }

    /// Plant (component 0): input u = var 0, outputs theta = 1, dtheta = 2 (no feedthrough).
    /// Controller (1): inputs theta = 0, dtheta = 1, output u = 2 depending on both.
    fn plant_controller_deps(p: Port) -> Vec<usize> {
        match (p.component, p.variable) {
            (1, 2) => vec![0, 1],
            _ => vec![],
        }
    }

    #[test]
    fn plant_outputs_first_then_controller_output() {
        // Written in the "wrong" order on purpose: u first.
        let links = vec![
            link((1, 2), (0, 0)),
            link((0, 1), (1, 0)),
            link((0, 2), (1, 1)),
        ];
        let order = propagation_order(&links, plant_controller_deps, name).unwrap();
        assert_eq!(order, vec![1, 2, 0]);
    }

    #[test]
    fn independent_links_keep_file_order() {
        let links = vec![link((0, 2), (1, 1)), link((0, 1), (1, 0))];
        assert_eq!(
            propagation_order(&links, |_| vec![], name).unwrap(),
            vec![0, 1]
        );
    }

    #[test]
    fn feedthrough_both_ways_is_an_algebraic_loop() {
        // Both components feed through: c0.v1 depends on c0.v0, c1.v1 on c1.v0.
        let links = vec![link((0, 1), (1, 0)), link((1, 1), (0, 0))];
        let err = propagation_order(
            &links,
            |p| if p.variable == 1 { vec![0] } else { vec![] },
            name,
        )
        .unwrap_err()
        .to_string();
        assert!(err.starts_with("algebraic loop: "), "{err}");
        assert!(
            err.contains("c0.v1 -> c1.v0 -> c1.v1 -> c0.v0 -> c0.v1"),
            "{err}"
        );
    }

    #[test]
    fn self_loop_is_reported() {
        let links = vec![link((0, 1), (0, 0))];
        let err = propagation_order(&links, |_| vec![0], name)
            .unwrap_err()
            .to_string();
        assert!(err.contains("c0.v1 -> c0.v0 -> c0.v1"), "{err}");
    }

    #[test]
    fn chain_of_three_is_ordered_along_the_feedthrough() {
        // c0 (no feedthrough) -> c1 (feedthrough) -> c2 (feedthrough) -> back to c0.
        let links = vec![
            link((2, 1), (0, 0)),
            link((1, 1), (2, 0)),
            link((0, 1), (1, 0)),
        ];
        let deps = |p: Port| {
            if p.component > 0 && p.variable == 1 {
                vec![0]
            } else {
                vec![]
            }
        };
        assert_eq!(
            propagation_order(&links, deps, name).unwrap(),
            vec![2, 1, 0]
        );
    }
}
