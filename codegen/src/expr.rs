//! The expression graph: hash-consed scalar expressions with simplification
//! on construction, symbolic differentiation, evaluation and operation counts.
//!
//! Every node is created through a [`Graph`] method that first simplifies
//! (constant folding; `x + 0`, `x · 1`, `x · 0`, `x · −1`; negations pulled
//! outward; constant factors merged) and then looks the node up in a hash
//! table, so an expression built twice is stored once: common
//! subexpressions are shared by construction. Operands of commutative nodes
//! are ordered, so `a·b` and `b·a` are the same node.
//!
//! Nodes only refer to nodes created before them, so the id order is a
//! topological order: emission walks ids upwards.

use std::collections::HashMap;

/// Handle of a node in a [`Graph`].
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Id(u32);

impl Id {
    /// Position of the node in the graph (its topological index).
    pub fn index(self) -> usize {
        self.0 as usize
    }

    /// The id of the node at topological index `i` (for walks over a graph).
    pub fn from_index(i: usize) -> Id {
        Id(i as u32)
    }
}

/// A symbolic input: element `index` of function argument `arg`
/// (e.g. `q[3]` is `Input { arg: 0, index: 3 }` when `q` is argument 0).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Input {
    /// Which argument array.
    pub arg: u8,
    /// Which element of it.
    pub index: u16,
}

/// The argument of a `sin`/`cos` node: `scale · input`. The scale is 1 for
/// a joint angle and a mimic joint's multiplier for the angle it follows
/// (its offset is folded in by the angle-sum identities).
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug)]
pub struct Angle {
    /// The input variable.
    pub input: Input,
    /// The scale, as `f64` bits.
    pub scale: u64,
}

impl Angle {
    /// `input` itself.
    pub fn of(input: Input) -> Self {
        Self {
            input,
            scale: 1.0f64.to_bits(),
        }
    }

    /// The scale.
    pub fn scale(self) -> f64 {
        f64::from_bits(self.scale)
    }

    /// True when the angle is the input itself.
    pub fn is_plain(self) -> bool {
        self.scale() == 1.0
    }
}

/// One node of the graph.
#[derive(Clone, Copy, PartialEq, Eq, Hash, Debug)]
pub enum Node {
    /// A finite constant (bit pattern; `-0.0` is stored as `0.0`).
    Const(u64),
    /// An input variable.
    Input(Input),
    /// `sin` of an input times a constant.
    Sin(Angle),
    /// `cos` of an input times a constant.
    Cos(Angle),
    /// `a + b`, `a ≤ b`.
    Add(Id, Id),
    /// `a · b`, `a ≤ b`.
    Mul(Id, Id),
    /// `−a`.
    Neg(Id),
    /// `a / b`.
    Div(Id, Id),
    /// `√a`.
    Sqrt(Id),
}

/// Arithmetic operation counts of a set of expressions (after sharing and
/// dead-code elimination). `neg` counts negations that cannot be folded into
/// a subtraction; `trig` counts `sin_cos` evaluations (one per joint variable).
#[derive(Clone, Copy, Default, Debug, PartialEq, Eq)]
pub struct OpCount {
    /// Additions and subtractions.
    pub add: usize,
    /// Multiplications.
    pub mul: usize,
    /// Divisions.
    pub div: usize,
    /// Square roots.
    pub sqrt: usize,
    /// `sin_cos` pairs.
    pub trig: usize,
    /// Stand-alone negations.
    pub neg: usize,
}

impl OpCount {
    /// All arithmetic operations, trig pairs counted once each.
    pub fn total(&self) -> usize {
        self.add + self.mul + self.div + self.sqrt + self.trig + self.neg
    }
}

impl std::fmt::Display for OpCount {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} add, {} mul, {} div, {} sqrt, {} sin_cos, {} neg ({} total)",
            self.add,
            self.mul,
            self.div,
            self.sqrt,
            self.trig,
            self.neg,
            self.total()
        )
    }
}

/// A hash-consed expression graph; see the module docs.
#[derive(Default, Debug, Clone)]
pub struct Graph {
    nodes: Vec<Node>,
    lookup: HashMap<Node, Id>,
}

fn canon(x: f64) -> u64 {
    // One zero, so that 0.0 and -0.0 share a node.
    if x == 0.0 { 0 } else { x.to_bits() }
}

impl Graph {
    /// An empty graph.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of nodes created so far.
    pub fn len(&self) -> usize {
        self.nodes.len()
    }

    /// True when no node exists.
    pub fn is_empty(&self) -> bool {
        self.nodes.is_empty()
    }

    /// The node behind `id`.
    pub fn node(&self, id: Id) -> Node {
        self.nodes[id.index()]
    }

    fn intern(&mut self, node: Node) -> Id {
        if let Some(&id) = self.lookup.get(&node) {
            return id;
        }
        let id = Id(u32::try_from(self.nodes.len()).expect("expression graph exceeds 2^32 nodes"));
        self.nodes.push(node);
        self.lookup.insert(node, id);
        id
    }

    /// The constant `x`. A finite Model can still fold to a non-finite
    /// constant (products of huge numbers overflow; `1/0` where the mass
    /// matrix is singular), so they are stored as they are and
    /// `generate` refuses to emit a function that uses one.
    pub fn constant(&mut self, x: f64) -> Id {
        self.intern(Node::Const(canon(x)))
    }

    /// `0`.
    pub fn zero(&mut self) -> Id {
        self.constant(0.0)
    }

    /// `1`.
    pub fn one(&mut self) -> Id {
        self.constant(1.0)
    }

    /// The input variable.
    pub fn input(&mut self, arg: u8, index: usize) -> Id {
        self.intern(Node::Input(Input {
            arg,
            index: index as u16,
        }))
    }

    /// The constant value of `id`, if it is a constant.
    pub fn value(&self, id: Id) -> Option<f64> {
        match self.node(id) {
            Node::Const(bits) => Some(f64::from_bits(bits)),
            _ => None,
        }
    }

    /// True when `id` is the constant 0.
    pub fn is_zero(&self, id: Id) -> bool {
        self.value(id) == Some(0.0)
    }

    /// The angle `id` stands for: an input, or a constant times an input.
    fn angle(&self, id: Id) -> Option<Angle> {
        match self.node(id) {
            Node::Input(i) => Some(Angle::of(i)),
            Node::Mul(c, x) => match (self.node(c), self.node(x)) {
                (Node::Const(k), Node::Input(i)) => Some(Angle { input: i, scale: k }),
                _ => None,
            },
            _ => None,
        }
    }

    /// `sin(x)`; `id` must be an input, a constant times an input (either
    /// possibly negated), or a constant.
    pub fn sin(&mut self, id: Id) -> Id {
        if let Node::Neg(x) = self.node(id) {
            let s = self.sin(x);
            return self.neg(s);
        }
        if let Node::Const(b) = self.node(id) {
            return self.constant(f64::from_bits(b).sin());
        }
        match self.angle(id) {
            Some(a) => self.intern(Node::Sin(a)),
            None => panic!(
                "sin of a node that is not a scaled input: {:?}",
                self.node(id)
            ),
        }
    }

    /// `cos(x)`, for the arguments [`Graph::sin`] takes.
    pub fn cos(&mut self, id: Id) -> Id {
        if let Node::Neg(x) = self.node(id) {
            return self.cos(x);
        }
        if let Node::Const(b) = self.node(id) {
            return self.constant(f64::from_bits(b).cos());
        }
        match self.angle(id) {
            Some(a) => self.intern(Node::Cos(a)),
            None => panic!(
                "cos of a node that is not a scaled input: {:?}",
                self.node(id)
            ),
        }
    }

    /// `−a`.
    pub fn neg(&mut self, a: Id) -> Id {
        match self.node(a) {
            Node::Const(b) => self.constant(-f64::from_bits(b)),
            Node::Neg(x) => x,
            _ => self.intern(Node::Neg(a)),
        }
    }

    /// `a + b`.
    pub fn add(&mut self, a: Id, b: Id) -> Id {
        match (self.node(a), self.node(b)) {
            (Node::Const(x), Node::Const(y)) => {
                return self.constant(f64::from_bits(x) + f64::from_bits(y));
            }
            (Node::Const(0), _) => return b,
            (_, Node::Const(0)) => return a,
            // −x + −y = −(x + y): one negation instead of two.
            (Node::Neg(x), Node::Neg(y)) => {
                let s = self.add(x, y);
                return self.neg(s);
            }
            // (x + c) + k = x + (c + k): the offsets of a chain merge.
            (Node::Const(k), Node::Add(..)) | (Node::Add(..), Node::Const(k)) => {
                let sum = if self.value(a).is_some() { b } else { a };
                if let Some((c, x)) = self.offset(sum) {
                    let ck = self.constant(c + f64::from_bits(k));
                    return self.add(x, ck);
                }
            }
            _ => {}
        }
        // Like terms: k₁·x + k₂·x = (k₁ + k₂)·x (with x + x = 2·x, x − x = 0),
        // so that a term reached along two paths is one node.
        let ((ka, xa), (kb, xb)) = (self.term(a), self.term(b));
        if xa == xb {
            return self.scale(ka + kb, xa);
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Add(a, b))
    }

    /// `id` as `k · x` with a constant `k` (1 for a plain node).
    fn term(&self, id: Id) -> (f64, Id) {
        match self.node(id) {
            Node::Neg(y) => {
                let (k, x) = self.term(y);
                (-k, x)
            }
            Node::Mul(c, x) => match self.value(c) {
                Some(k) => (k, x),
                None => (1.0, id),
            },
            _ => (1.0, id),
        }
    }

    /// `id` as `x + c` with a constant `c`, if it is such a sum.
    fn offset(&self, id: Id) -> Option<(f64, Id)> {
        let Node::Add(a, b) = self.node(id) else {
            return None;
        };
        match (self.value(a), self.value(b)) {
            (Some(c), _) => Some((c, b)),
            (_, Some(c)) => Some((c, a)),
            _ => None,
        }
    }

    /// `a − b`.
    pub fn sub(&mut self, a: Id, b: Id) -> Id {
        let nb = self.neg(b);
        self.add(a, nb)
    }

    /// `a · b`.
    pub fn mul(&mut self, a: Id, b: Id) -> Id {
        match (self.node(a), self.node(b)) {
            (Node::Const(x), Node::Const(y)) => {
                return self.constant(f64::from_bits(x) * f64::from_bits(y));
            }
            (Node::Const(0), _) | (_, Node::Const(0)) => return self.zero(),
            (Node::Const(_), _) => return self.scale(f64::from_bits(self.bits(a)), b),
            (_, Node::Const(_)) => return self.scale(f64::from_bits(self.bits(b)), a),
            (Node::Neg(x), Node::Neg(y)) => return self.mul(x, y),
            (Node::Neg(x), _) => {
                let p = self.mul(x, b);
                return self.neg(p);
            }
            (_, Node::Neg(y)) => {
                let p = self.mul(a, y);
                return self.neg(p);
            }
            _ => {}
        }
        let (a, b) = if a <= b { (a, b) } else { (b, a) };
        self.intern(Node::Mul(a, b))
    }

    fn bits(&self, id: Id) -> u64 {
        match self.node(id) {
            Node::Const(b) => b,
            _ => unreachable!(),
        }
    }

    /// `k · x` for a constant `k`: factors merge, signs move outward, so
    /// `−0.5·x` is `−(0.5·x)` and shares `0.5·x`.
    fn scale(&mut self, k: f64, x: Id) -> Id {
        if k == 0.0 {
            return self.zero();
        }
        if k < 0.0 {
            let p = self.scale(-k, x);
            return self.neg(p);
        }
        if k == 1.0 {
            return x;
        }
        match self.node(x) {
            Node::Const(b) => self.constant(k * f64::from_bits(b)),
            Node::Neg(y) => {
                let p = self.scale(k, y);
                self.neg(p)
            }
            Node::Mul(c, y) if self.value(c).is_some() => {
                let kc = k * self.value(c).unwrap();
                self.scale(kc, y)
            }
            _ => {
                let kc = self.constant(k);
                self.intern(Node::Mul(kc, x))
            }
        }
    }

    /// `a / b`.
    pub fn div(&mut self, a: Id, b: Id) -> Id {
        if let Some(y) = self.value(b) {
            if y == 1.0 {
                return a;
            }
            if y == -1.0 {
                return self.neg(a);
            }
        }
        if self.is_zero(a) {
            return a;
        }
        if let (Some(x), Some(y)) = (self.value(a), self.value(b)) {
            return self.constant(x / y);
        }
        self.intern(Node::Div(a, b))
    }

    /// `√a`.
    pub fn sqrt(&mut self, a: Id) -> Id {
        match self.value(a) {
            Some(x) => self.constant(x.sqrt()),
            None => self.intern(Node::Sqrt(a)),
        }
    }

    /// `Σ terms` (left fold; zero for an empty list).
    pub fn sum(&mut self, terms: impl IntoIterator<Item = Id>) -> Id {
        let mut acc = self.zero();
        for t in terms {
            acc = self.add(acc, t);
        }
        acc
    }

    /// Derivative of every id in `of` with respect to input `wrt`.
    pub fn diff(&mut self, of: &[Id], wrt: Input) -> Vec<Id> {
        let one = self.one();
        self.diff_along(of, &HashMap::from([(wrt, one)]))
    }

    /// Directional (forward-mode) derivative of every id in `of`: input `i`
    /// moves with rate `tangent[i]` (inputs not in the map stand still). With
    /// `q_k ↦ q̇_k` this is the time derivative, e.g. `Ṁ` in one pass.
    pub fn diff_along(&mut self, of: &[Id], tangent: &HashMap<Input, Id>) -> Vec<Id> {
        let mut memo: HashMap<Id, Id> = HashMap::new();
        of.iter()
            .map(|&id| self.diff_one(id, tangent, &mut memo))
            .collect()
    }

    fn diff_one(
        &mut self,
        root: Id,
        tangent: &HashMap<Input, Id>,
        memo: &mut HashMap<Id, Id>,
    ) -> Id {
        // Iterative post-order so that deep graphs cannot overflow the stack.
        let mut stack = vec![(root, false)];
        while let Some((id, expanded)) = stack.pop() {
            if memo.contains_key(&id) {
                continue;
            }
            let node = self.node(id);
            let children: Vec<Id> = match node {
                Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => vec![a, b],
                Node::Neg(a) | Node::Sqrt(a) => vec![a],
                _ => vec![],
            };
            if !expanded && children.iter().any(|c| !memo.contains_key(c)) {
                stack.push((id, true));
                stack.extend(children.into_iter().map(|c| (c, false)));
                continue;
            }
            let d = match node {
                Node::Const(_) => self.zero(),
                Node::Input(i) => match tangent.get(&i) {
                    Some(&t) => t,
                    None => self.zero(),
                },
                // d sin(k x) = k cos(k x) dx, d cos(k x) = −k sin(k x) dx.
                Node::Sin(a) => match tangent.get(&a.input) {
                    Some(&t) => {
                        let c = self.intern(Node::Cos(a));
                        let k = self.constant(a.scale());
                        let kt = self.mul(k, t);
                        self.mul(c, kt)
                    }
                    None => self.zero(),
                },
                Node::Cos(a) => match tangent.get(&a.input) {
                    Some(&t) => {
                        let s = self.intern(Node::Sin(a));
                        let k = self.constant(a.scale());
                        let kt = self.mul(k, t);
                        let st = self.mul(s, kt);
                        self.neg(st)
                    }
                    None => self.zero(),
                },
                Node::Add(a, b) => {
                    let (da, db) = (memo[&a], memo[&b]);
                    self.add(da, db)
                }
                Node::Mul(a, b) => {
                    let (da, db) = (memo[&a], memo[&b]);
                    let x = self.mul(da, b);
                    let y = self.mul(a, db);
                    self.add(x, y)
                }
                Node::Neg(a) => {
                    let da = memo[&a];
                    self.neg(da)
                }
                Node::Div(a, b) => {
                    // (a/b)' = (a' − (a/b)·b') / b
                    let (da, db) = (memo[&a], memo[&b]);
                    let q = self.div(a, b);
                    let t = self.mul(q, db);
                    let num = self.sub(da, t);
                    self.div(num, b)
                }
                Node::Sqrt(a) => {
                    // (√a)' = a' / (2√a)
                    let da = memo[&a];
                    let two_r = self.scale(2.0, id);
                    self.div(da, two_r)
                }
            };
            memo.insert(id, d);
        }
        memo[&root]
    }

    /// `of` with each input in `with` replaced by its expression, rebuilt
    /// through the simplifier (so the result shares nodes with the rest of
    /// the graph). Used to hold an input fixed while differentiating and
    /// only then give it its value (`q̈ = FD(q, …)` in `∂τ/∂q` at `q̈` fixed).
    ///
    /// # Panics
    /// If a substituted input is the argument of a `sin`/`cos` node (those
    /// take inputs only; no caller substitutes an angle).
    pub fn substitute(&mut self, of: &[Id], with: &HashMap<Input, Id>) -> Vec<Id> {
        let live = self.live(of);
        let end = of.iter().map(|o| o.index() + 1).max().unwrap_or(0);
        let mut new: Vec<Id> = (0..end).map(Id::from_index).collect();
        for i in 0..end {
            if !live[i] {
                continue;
            }
            let unchanged = |x: Id| new[x.index()] == x;
            let same = match self.nodes[i] {
                Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => unchanged(a) && unchanged(b),
                Node::Neg(a) | Node::Sqrt(a) => unchanged(a),
                _ => false,
            };
            if same {
                continue;
            }
            new[i] = match self.nodes[i] {
                Node::Const(_) => new[i],
                Node::Input(x) => with.get(&x).copied().unwrap_or(new[i]),
                Node::Sin(a) | Node::Cos(a) => {
                    assert!(!with.contains_key(&a.input), "substituted an angle");
                    new[i]
                }
                Node::Add(a, b) => self.add(new[a.index()], new[b.index()]),
                Node::Mul(a, b) => self.mul(new[a.index()], new[b.index()]),
                Node::Div(a, b) => self.div(new[a.index()], new[b.index()]),
                Node::Neg(a) => self.neg(new[a.index()]),
                Node::Sqrt(a) => self.sqrt(new[a.index()]),
            };
        }
        of.iter().map(|o| new[o.index()]).collect()
    }

    /// Evaluates `outputs` with `inputs(input)` giving each input's value.
    pub fn eval(&self, outputs: &[Id], inputs: impl Fn(Input) -> f64) -> Vec<f64> {
        let live = self.live(outputs);
        let mut val = vec![0.0; self.nodes.len()];
        for (i, node) in self.nodes.iter().enumerate() {
            if !live[i] {
                continue;
            }
            val[i] = match *node {
                Node::Const(b) => f64::from_bits(b),
                Node::Input(x) => inputs(x),
                Node::Sin(a) => (a.scale() * inputs(a.input)).sin(),
                Node::Cos(a) => (a.scale() * inputs(a.input)).cos(),
                Node::Add(a, b) => val[a.index()] + val[b.index()],
                Node::Mul(a, b) => val[a.index()] * val[b.index()],
                Node::Neg(a) => -val[a.index()],
                Node::Div(a, b) => val[a.index()] / val[b.index()],
                Node::Sqrt(a) => val[a.index()].sqrt(),
            };
        }
        outputs.iter().map(|o| val[o.index()]).collect()
    }

    /// Which nodes `outputs` depend on (dead-code elimination).
    pub fn live(&self, outputs: &[Id]) -> Vec<bool> {
        let mut live = vec![false; self.nodes.len()];
        for o in outputs {
            live[o.index()] = true;
        }
        for i in (0..self.nodes.len()).rev() {
            if !live[i] {
                continue;
            }
            match self.nodes[i] {
                Node::Add(a, b) | Node::Mul(a, b) | Node::Div(a, b) => {
                    live[a.index()] = true;
                    live[b.index()] = true;
                }
                Node::Neg(a) | Node::Sqrt(a) => live[a.index()] = true,
                Node::Sin(a) | Node::Cos(a) => {
                    if let Some(&id) = self.lookup.get(&Node::Input(a.input)) {
                        live[id.index()] = true;
                    }
                }
                _ => {}
            }
        }
        live
    }

    /// Operation counts of `outputs` after sharing and dead-code elimination.
    ///
    /// A negation feeding only additions is free (it becomes a subtraction);
    /// `sin` and `cos` of the same input count as one `sin_cos`.
    pub fn op_count(&self, outputs: &[Id]) -> OpCount {
        let live = self.live(outputs);
        let mut count = OpCount::default();
        let mut trig_inputs = std::collections::HashSet::new();
        let mut neg_needed = vec![false; self.nodes.len()];
        for o in outputs {
            neg_needed[o.index()] = true;
        }
        for (i, node) in self.nodes.iter().enumerate() {
            if !live[i] {
                continue;
            }
            match *node {
                Node::Add(a, b) => {
                    count.add += 1;
                    // Both operands negated cannot occur (folded); one is a subtraction.
                    let _ = (a, b);
                }
                Node::Mul(..) => count.mul += 1,
                Node::Div(a, b) => {
                    count.div += 1;
                    for x in [a, b] {
                        neg_needed[x.index()] = true;
                    }
                }
                Node::Sqrt(a) => {
                    count.sqrt += 1;
                    neg_needed[a.index()] = true;
                }
                Node::Sin(x) | Node::Cos(x) => {
                    trig_inputs.insert(x);
                }
                _ => {}
            }
        }
        for (i, node) in self.nodes.iter().enumerate() {
            if live[i] && matches!(node, Node::Neg(_)) && neg_needed[i] {
                count.neg += 1;
            }
        }
        count.trig = trig_inputs.len();
        count
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sharing_and_folding() {
        let mut g = Graph::new();
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let a = g.mul(x, y);
        let b = g.mul(y, x);
        assert_eq!(a, b, "commutative operands are ordered");
        let one = g.one();
        let zero = g.zero();
        assert_eq!(g.mul(x, one), x);
        assert_eq!(g.mul(x, zero), zero);
        assert_eq!(g.add(x, zero), x);
        let m1 = g.constant(-1.0);
        let nx = g.mul(m1, x);
        assert_eq!(g.node(nx), Node::Neg(x));
        assert_eq!(g.neg(nx), x);
        assert_eq!(g.sub(x, x), zero);
        let half = g.constant(0.5);
        let mhalf = g.constant(-0.5);
        let p = g.mul(half, x);
        let q = g.mul(mhalf, x);
        assert_eq!(
            g.node(q),
            Node::Neg(p),
            "sign moves outward and shares 0.5·x"
        );
        let two = g.constant(2.0);
        let p2 = g.mul(two, p);
        assert_eq!(p2, x, "2·(0.5·x) folds to x");
    }

    #[test]
    fn like_terms_and_offsets_merge() {
        let mut g = Graph::new();
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let xy = g.mul(x, y);
        let k = |g: &mut Graph, c: f64, e: Id| {
            let c = g.constant(c);
            g.mul(c, e)
        };
        // A term reached along two paths: 0.0825·t + 0.0825·t is 0.165·t.
        let a = k(&mut g, 0.0825, xy);
        let twice = g.add(a, a);
        assert_eq!(twice, k(&mut g, 0.165, xy));
        let half = k(&mut g, 0.5, xy);
        assert_eq!(g.add(half, half), xy, "0.5·t + 0.5·t is t");
        let three = k(&mut g, 3.0, xy);
        let nthree = g.neg(three);
        let two = k(&mut g, 2.0, xy);
        let sum = g.add(two, nthree);
        assert_eq!(g.node(sum), Node::Neg(xy), "2·t − 3·t is −t");
        let zero = g.zero();
        assert_eq!(g.sub(three, three), zero);
        let unlike = g.add(x, xy);
        assert!(
            matches!(g.node(unlike), Node::Add(..)),
            "unlike terms stay a sum"
        );
        // Offsets: (x + 1) + 2 is x + 3, whichever side the constants are on.
        let one = g.one();
        let x1 = g.add(x, one);
        let c2 = g.constant(2.0);
        let c3 = g.constant(3.0);
        let x3 = g.add(x, c3);
        assert_eq!(g.add(x1, c2), x3);
        assert_eq!(g.add(c2, x1), x3);
        let m1 = g.constant(-1.0);
        assert_eq!(g.add(x1, m1), x, "(x + 1) − 1 is x");
    }

    #[test]
    fn derivatives_of_trig_products() {
        let mut g = Graph::new();
        let q0 = g.input(0, 0);
        let q1 = g.input(0, 1);
        let s0 = g.sin(q0);
        let c1 = g.cos(q1);
        let e = g.mul(s0, c1); // sin q0 cos q1
        let r = g.sqrt(e);
        let d = g.diff(&[e, r], Input { arg: 0, index: 1 });
        let v = [0.7, -0.3];
        let at = |i: Input| v[i.index as usize];
        let got = g.eval(&d, at);
        let want_e = -(0.7f64).sin() * (-0.3f64).sin();
        assert!((got[0] - want_e).abs() < 1e-15);
        let ev = (0.7f64).sin() * (-0.3f64).cos();
        assert!((got[1] - want_e / (2.0 * ev.sqrt())).abs() < 1e-15);
    }

    #[test]
    fn op_count_counts_shared_work_once() {
        let mut g = Graph::new();
        let x = g.input(0, 0);
        let y = g.input(0, 1);
        let xy = g.mul(x, y);
        let a = g.add(xy, x);
        let b = g.sub(xy, y); // subtraction: the negation is free
        let c = g.count_probe(a, b);
        assert_eq!(c.mul, 1);
        assert_eq!(c.add, 2);
        assert_eq!(c.neg, 0);
    }

    impl Graph {
        fn count_probe(&self, a: Id, b: Id) -> OpCount {
            self.op_count(&[a, b])
        }
    }
}
