#include <throng/crowd/agent_state.hpp>

int main() {
  throng::crowd::AgentState crowd;
  crowd.add({});
  return crowd.size() == 1 ? 0 : 1;
}
