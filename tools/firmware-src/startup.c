/* Reset handler and vector table of the firmware (Cortex-M4F / M7 on QEMU's
 * MPS2 boards): enable the FPU, copy .data, clear .bss, run main, report the
 * exit over semihosting. */
#include <stdint.h>

extern uint32_t _estack, _sidata, _sdata, _edata, _sbss, _ebss;
int main(void);
void fw_exit(int code);
void fw_puts(const char *s);

void Reset_Handler(void) {
    /* CPACR: full access to CP10/CP11 (the FPU) before any FP instruction. */
    *(volatile uint32_t *)0xE000ED88u |= 0xFu << 20;
    __asm__ volatile("dsb\n\tisb" ::: "memory");
    for (uint32_t *s = &_sidata, *d = &_sdata; d < &_edata;) *d++ = *s++;
    for (uint32_t *d = &_sbss; d < &_ebss;) *d++ = 0;
    fw_exit(main());
}

static void Fault_Handler(void) {
    fw_puts("FAULT\n");
    fw_exit(3);
}

__attribute__((section(".isr_vector"), used)) static void (*const vectors[16])(void) = {
    (void (*)(void))(&_estack), Reset_Handler, Fault_Handler, Fault_Handler,
    Fault_Handler, Fault_Handler, Fault_Handler, 0, 0, 0, 0,
    Fault_Handler, Fault_Handler, 0, Fault_Handler, Fault_Handler,
};
