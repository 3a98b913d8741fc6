// Bare-metal start-up for the Cortex-M4F check under QEMU (mps2-an386):
// the vector table and a reset handler that enables the FPU before any float
// code runs, sets up .data/.bss and the semihosting C library
// (--specs=rdimon.specs), then exits through semihosting with main's status.
#include <cstdint>
#include <cstdlib>
#include <cstring>

extern "C" {
extern std::uint32_t __data_load;
extern std::uint32_t __data_start;
extern std::uint32_t __data_end;
extern std::uint32_t __bss_start__;
extern std::uint32_t __bss_end__;
extern std::uint32_t __stack_top;
void initialise_monitor_handles();
void __libc_init_array();
int main();

// Coprocessor Access Control Register (ARMv7-M ARM B3.2.20): full access to
// CP10 and CP11, the single-precision FPU.
constexpr std::uintptr_t kCpacr = 0xE000ED88u;
constexpr std::uint32_t kFpuFullAccess = 0xFu << 20;

void ResetHandler() {
  *reinterpret_cast<volatile std::uint32_t*>(kCpacr) |= kFpuFullAccess;
  __asm volatile("dsb\n\tisb");
  const auto bytes = [](const std::uint32_t* begin, const std::uint32_t* end) {
    return static_cast<std::size_t>(end - begin) * sizeof(std::uint32_t);
  };
  std::memcpy(&__data_start, &__data_load, bytes(&__data_start, &__data_end));
  std::memset(&__bss_start__, 0, bytes(&__bss_start__, &__bss_end__));
  initialise_monitor_handles();
  __libc_init_array();
  std::exit(main());
}

// Any fault ends the run with a status the check reports as a crash.
void FaultHandler() { std::_Exit(3); }

using Handler = void (*)();
// Initial stack pointer, then the exceptions 1..15 of ARMv7-M.
__attribute__((section(".vectors"), used)) const Handler kVectors[16] = {
    reinterpret_cast<Handler>(&__stack_top),
    ResetHandler,
    FaultHandler,  // NMI
    FaultHandler,  // HardFault
    FaultHandler,  // MemManage
    FaultHandler,  // BusFault
    FaultHandler,  // UsageFault
    nullptr,
    nullptr,
    nullptr,
    nullptr,
    FaultHandler,  // SVCall
    FaultHandler,  // DebugMonitor
    nullptr,
    FaultHandler,  // PendSV
    FaultHandler,  // SysTick
};
}
