cti_add_library(network INSTALL
  SOURCES communication_graph.cpp lossy_channel.cpp message_codec.cpp agreement.cpp held_functions.cpp
          leader_agent.cpp flooding_agent.cpp consensus_agent.cpp
  PUBLIC cti::coordination
  PRIVATE fmt::fmt)
