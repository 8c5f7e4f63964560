// P-ClearPath: the batch driver (grouping, gather, SIMD kernel, scatter).
namespace throng::crowd::clearpath {}
