/*
 * main.c — the STM32L431 product image: bring the board up, then run the firmware main
 * loop forever, sleeping between passes.
 */
#include "board.h"
#include "cortex_m.h"
#include "firmware/app.h"

/* All firmware state, static: no heap. */
static struct app s_app;

int main(void)
{
    board_init();
    app_init(&s_app, &board_hal);
    for (;;) {
        app_poll(&s_app);
        /* Sleep until the next interrupt: UART byte, 1 kHz SysTick, TIM2 wrap. A byte that
         * arrives between app_poll() and WFI waits at most one SysTick (1 ms). */
        cm_wfi();
    }
}
