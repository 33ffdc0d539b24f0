#include "Vt.h"
#include "verilated.h"
#include <cstdio>
int main() {
    Vt top;
    int bad = 0;
    for (int s = 0; s < 8; ++s) {
        top.s = s; top.eval();
        int want = ((0x13 >> s) & 1) | ((0x8 >> s) & 1);
        printf("s=%d y=%d expected %d%s\n", s, (int)top.y, want, top.y != want ? "  <-- WRONG" : "");
        bad += top.y != want;
    }
    return bad != 0;
}
