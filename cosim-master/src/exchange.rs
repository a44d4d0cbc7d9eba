//! How values travel along the connections at a communication point.
//!
//! The connections are taken in the propagation order `P`. A run of consecutive Real
//! connections that leave the same component (and do not come back to it) is one *group*:
//! its outputs are read with one `fmi2GetReal`, then each receiving component gets its
//! inputs with one `fmi2SetReal`, in the order the receivers first appear. This gives the
//! values of one `fmi2GetReal`/`fmi2SetReal` pair per connection: setting an input of another
//! component cannot change the outputs of the sending one, and getters do not change an
//! FMU's state. Every other connection (Integer, Boolean, String, or from a component to
//! itself) is exchanged alone, as before.
//!
//! For the 9.1 loop this is 4 calls per point instead of 6 (`plant.theta`, `plant.dtheta` ->
//! `ctrl` together, then `ctrl.u` -> `plant`).

use crate::error::{Error, Result};
use crate::fmi::Instance;
use crate::system::{Conversion, Link, System};
use crate::value::{Value, VarType};

/// The receivers of one group in one component.
#[derive(Debug)]
struct Receiver {
    component: usize,
    /// Value references of its inputs, in connection order.
    vrs: Vec<u32>,
    /// For each input: the position of its value among the group's reads, and the
    /// connection's conversion.
    sources: Vec<(usize, Conversion)>,
    /// Scratch for the converted values.
    values: Vec<f64>,
}

#[derive(Debug)]
enum Group {
    /// Real connections from one component.
    Reals {
        from: usize,
        /// Value references read from `from`.
        vrs: Vec<u32>,
        receivers: Vec<Receiver>,
        /// The connections, for messages.
        links: Vec<Link>,
        /// The values read.
        read: Vec<f64>,
    },
    /// One connection exchanged by itself; `pending` holds its value between the reads and
    /// the writes of a Jacobi exchange.
    Single { link: Link, pending: Value },
}

/// The connections of a system in propagation order, grouped for exchange.
#[derive(Debug)]
pub(crate) struct Exchange {
    groups: Vec<Group>,
}

fn is_real(system: &System, link: &Link) -> bool {
    system.variable(link.from).var_type == VarType::Real
        && system.variable(link.to).var_type == VarType::Real
}

impl Exchange {
    /// The groups for the connections `order` (indices into `system.links`).
    pub(crate) fn new(system: &System, order: &[usize]) -> Self {
        let mut groups: Vec<Group> = Vec::new();
        for &l in order {
            let link = system.links[l];
            let from = link.from.component;
            if !is_real(system, &link) || link.to.component == from {
                groups.push(Group::Single {
                    link,
                    pending: Value::Real(0.0),
                });
                continue;
            }
            let joins = matches!(groups.last(), Some(Group::Reals { from: f, .. }) if *f == from);
            if !joins {
                groups.push(Group::Reals {
                    from,
                    vrs: Vec::new(),
                    receivers: Vec::new(),
                    links: Vec::new(),
                    read: Vec::new(),
                });
            }
            let Some(Group::Reals {
                vrs,
                receivers,
                links,
                read,
                ..
            }) = groups.last_mut()
            else {
                unreachable!("a Reals group was pushed above");
            };
            let slot = vrs.len();
            vrs.push(system.variable(link.from).value_reference);
            read.push(0.0);
            links.push(link);
            let to = link.to.component;
            let at = match receivers.iter().position(|r| r.component == to) {
                Some(i) => i,
                None => {
                    receivers.push(Receiver {
                        component: to,
                        vrs: Vec::new(),
                        sources: Vec::new(),
                        values: Vec::new(),
                    });
                    receivers.len() - 1
                }
            };
            let r = &mut receivers[at];
            r.vrs.push(system.variable(link.to).value_reference);
            r.sources.push((slot, link.conversion));
            r.values.push(0.0);
        }
        Exchange { groups }
    }

    /// Gauss-Seidel: each group is read, then written, in order.
    pub(crate) fn propagate(
        &mut self,
        system: &System,
        instances: &mut [Instance],
        t: f64,
    ) -> Result<()> {
        for g in &mut self.groups {
            read(g, system, instances, t)?;
            write(g, system, instances, t)?;
        }
        Ok(())
    }

    /// Jacobi: every group is read first, then every group is written.
    pub(crate) fn exchange_delayed(
        &mut self,
        system: &System,
        instances: &mut [Instance],
        t: f64,
    ) -> Result<()> {
        for g in &mut self.groups {
            read(g, system, instances, t)?;
        }
        for g in &mut self.groups {
            write(g, system, instances, t)?;
        }
        Ok(())
    }
}

fn read(g: &mut Group, system: &System, instances: &mut [Instance], t: f64) -> Result<()> {
    match g {
        Group::Reals {
            from,
            vrs,
            links,
            read,
            ..
        } => instances[*from]
            .get_real(vrs, read)
            .map_err(|e| annotate(e, system, links, t)),
        Group::Single { link, pending } => {
            let v = instances[link.from.component]
                .get(system.variable(link.from))
                .map_err(|e| annotate(e, system, std::slice::from_ref(link), t))?;
            *pending = link.conversion.apply(v);
            Ok(())
        }
    }
}

fn write(g: &mut Group, system: &System, instances: &mut [Instance], t: f64) -> Result<()> {
    match g {
        Group::Reals {
            receivers,
            links,
            read,
            ..
        } => {
            for r in receivers.iter_mut() {
                for (out, &(slot, c)) in r.values.iter_mut().zip(&r.sources) {
                    let x = read[slot];
                    *out = if c.is_identity() {
                        x
                    } else {
                        c.factor * x + c.offset
                    };
                }
                instances[r.component]
                    .set_real(&r.vrs, &r.values)
                    .map_err(|e| annotate(e, system, links, t))?;
            }
            Ok(())
        }
        Group::Single { link, pending } => instances[link.to.component]
            .set(system.variable(link.to), pending)
            .map_err(|e| annotate(e, system, std::slice::from_ref(link), t)),
    }
}

/// Names the connections of a failed exchange in the error.
fn annotate(e: Error, system: &System, links: &[Link], t: f64) -> Error {
    let names: Vec<String> = links
        .iter()
        .map(|l| format!("{} -> {}", system.port_name(l.from), system.port_name(l.to)))
        .collect();
    crate::master::annotate(e, &format!("propagating {} at t={t}", names.join(", ")))
}
