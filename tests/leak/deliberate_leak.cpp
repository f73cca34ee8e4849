// The leak check's positive control: leaks one 4096-byte block on purpose, so that a test shows
// LeakSanitizer reporting leaks under the very options the leak check runs phasespace with.
#include <cstdlib>
#include <cstring>

int main() {
    void* volatile block = std::malloc(4096);
    std::memset(block, 1, 4096);
    block = nullptr;  // the last reference is gone: a direct leak
    return 0;
}
