// sloshdock command-line tool: a thin layer over the library (commands are added per issue).
#include <cstdio>

int main() {
  std::printf("sloshdock: command-line interface under construction\n");
  return 0;
}
