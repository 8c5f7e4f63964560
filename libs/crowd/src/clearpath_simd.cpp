// P-ClearPath's inter-agent SIMD kernel (compiled with -mavx2).
namespace throng::crowd::clearpath {}
