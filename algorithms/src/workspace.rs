//! Where the algorithms keep their per-body values: on the stack, sized by a
//! const generic, for the allocation-free runtime; on the heap for the code
//! generator, whose robots are sized at run time.

/// A family of buffers, one per element type (the algorithms need motions,
/// forces, inertias and transforms per body).
pub trait Arena {
    /// A buffer of `T`s.
    type Buf<T: Copy>: AsRef<[T]> + AsMut<[T]>;
    /// A buffer of `len` copies of `fill`.
    ///
    /// # Panics
    /// If the arena cannot hold `len` values.
    fn buf<T: Copy>(len: usize, fill: T) -> Self::Buf<T>;
}

/// Arrays of `N` on the stack; `len ≤ N` entries are used.
#[derive(Clone, Copy, Debug)]
pub struct Stack<const N: usize>;

impl<const N: usize> Arena for Stack<N> {
    type Buf<T: Copy> = [T; N];
    fn buf<T: Copy>(len: usize, fill: T) -> [T; N] {
        assert!(len <= N, "{len} bodies do not fit a stack arena of {N}");
        [fill; N]
    }
}

/// Vectors on the heap.
#[derive(Clone, Copy, Debug)]
pub struct Heap;

impl Arena for Heap {
    type Buf<T: Copy> = Vec<T>;
    fn buf<T: Copy>(len: usize, fill: T) -> Vec<T> {
        vec![fill; len]
    }
}
