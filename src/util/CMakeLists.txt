tsb_add_layer(util
  SRCS config.cpp fs.cpp interrupt.cpp log.cpp parse.cpp thread_pool.cpp timer.cpp
  DEPS fmt::fmt yaml-cpp Threads::Threads)
