# Google Benchmark kernels: tsb_add_benchmark(<name> SRCS ... LINK ...).
