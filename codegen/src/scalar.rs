//! The expression graph as a [`Scalar`]: a [`Sym`] is a node handle, and
//! arithmetic on handles appends shared, folded nodes to the graph of the
//! enclosing [`Graph::scope`]. Running one of `symdyn_algorithms`'
//! algorithms on handles records it; that record is the emitted code, so the
//! generator and the numeric runtime run one source.
//!
//! The graph lives in a thread-local slot for the duration of a scope (the
//! handles are `Copy` and carry no reference), the way an operator-overloading
//! AD tape does; outside a scope, an operation on a handle panics.

use core::cell::RefCell;
use core::ops::{Add, Div, Mul, Neg, Sub};

use symdyn_algorithms::Scalar;

use crate::expr::{Graph, Id};

thread_local! {
    static GRAPH: RefCell<Option<Graph>> = const { RefCell::new(None) };
}

/// A node of the expression graph of the enclosing [`Graph::scope`], as a scalar.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(transparent)]
pub struct Sym(pub Id);

fn with<R>(f: impl FnOnce(&mut Graph) -> R) -> R {
    GRAPH.with(|slot| {
        let mut slot = slot.borrow_mut();
        let g = slot
            .as_mut()
            .expect("a symbolic scalar was used outside Graph::scope");
        f(g)
    })
}

impl Graph {
    /// Runs `f` with this graph as the one [`Sym`] arithmetic appends to
    /// (moved into the scope and back, so `f` cannot also hold `&mut self`).
    ///
    /// # Panics
    /// When nested in another scope on the same thread.
    pub fn scope<R>(&mut self, f: impl FnOnce() -> R) -> R {
        struct Restore<'g>(&'g mut Graph);
        impl Drop for Restore<'_> {
            fn drop(&mut self) {
                if let Some(g) = GRAPH.with(|slot| slot.borrow_mut().take()) {
                    *self.0 = g;
                }
            }
        }
        let graph = std::mem::take(self);
        GRAPH.with(|slot| {
            let mut slot = slot.borrow_mut();
            assert!(slot.is_none(), "Graph::scope does not nest");
            *slot = Some(graph);
        });
        let _restore = Restore(self);
        f()
    }
}

macro_rules! binary {
    ($trait:ident, $method:ident, $graph_op:ident) => {
        impl $trait for Sym {
            type Output = Sym;
            fn $method(self, rhs: Sym) -> Sym {
                Sym(with(|g| g.$graph_op(self.0, rhs.0)))
            }
        }
    };
}
binary!(Add, add, add);
binary!(Sub, sub, sub);
binary!(Mul, mul, mul);
binary!(Div, div, div);

impl Neg for Sym {
    type Output = Sym;
    fn neg(self) -> Sym {
        Sym(with(|g| g.neg(self.0)))
    }
}

impl Sym {
    /// The input variable `index` of argument `arg`.
    pub fn input(arg: u8, index: usize) -> Sym {
        Sym(with(|g| g.input(arg, index)))
    }
}

impl Scalar for Sym {
    fn constant(c: f64) -> Self {
        Sym(with(|g| g.constant(c)))
    }
    fn sin(self) -> Self {
        Sym(with(|g| g.sin(self.0)))
    }
    fn cos(self) -> Self {
        Sym(with(|g| g.cos(self.0)))
    }
    fn sqrt(self) -> Self {
        Sym(with(|g| g.sqrt(self.0)))
    }
    fn is_structural_zero(self) -> bool {
        with(|g| g.value(self.0) == Some(0.0))
    }
}

/// Handles of the graph nodes `ids`.
pub fn syms(ids: &[Id]) -> Vec<Sym> {
    ids.iter().map(|&i| Sym(i)).collect()
}
