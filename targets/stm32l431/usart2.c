/*
 * usart2.c — USART2 driver: ISR <-> ring buffers, nothing else in interrupt context.
 */
#include "usart2.h"

#include <limits.h>

#include "byte_ring.h"
#include "clock.h"
#include "stm32l431_regs.h"

#define USART2_IRQ_PRIORITY 2u
#define PIN_TX 2u
#define PIN_RX 3u

void USART2_IRQHandler(void);

static uint8_t s_rx_storage[USART2_RX_BUFFER_BYTES];
static uint8_t s_tx_storage[USART2_TX_BUFFER_BYTES];
static struct byte_ring s_rx; /* ISR produces, main loop consumes */
static struct byte_ring s_tx; /* main loop produces, ISR consumes */
static volatile uint32_t s_rx_overflows;
static volatile uint32_t s_rx_errors;

static void gpio_pin_af(uint32_t pin, uint32_t af)
{
    GPIOA_MODER = (GPIOA_MODER & ~(3u << (2u * pin))) | (GPIO_MODE_AF << (2u * pin));
    GPIOA_AFRL = (GPIOA_AFRL & ~(0xFu << (4u * pin))) | (af << (4u * pin));
}

void usart2_init(uint32_t baud)
{
    (void)byte_ring_init(&s_rx, s_rx_storage, USART2_RX_BUFFER_BYTES);
    (void)byte_ring_init(&s_tx, s_tx_storage, USART2_TX_BUFFER_BYTES);

    RCC_AHB2ENR |= RCC_AHB2ENR_GPIOAEN;
    RCC_APB1ENR1 |= RCC_APB1ENR1_USART2EN;
    (void)RCC_APB1ENR1;
    RCC_CCIPR &= ~RCC_CCIPR_USART2SEL_MASK; /* kernel clock = PCLK1 */

    gpio_pin_af(PIN_TX, GPIO_AF7_USART);
    gpio_pin_af(PIN_RX, GPIO_AF7_USART);
    /* Pull-up on RX: an unconnected line idles high instead of producing framing noise. */
    GPIOA_PUPDR = (GPIOA_PUPDR & ~(3u << (2u * PIN_RX))) | (GPIO_PULL_UP << (2u * PIN_RX));

    USART2_CR1 = 0u; /* UE = 0: BRR and the frame format are writable only while disabled */
    USART2_CR2 = 0u; /* 1 stop bit */
    USART2_CR3 = 0u;
    /* Oversampling by 16: BRR = f_ck / baud, rounded (16 MHz / 19200 -> 833, 0.04 % off). */
    USART2_BRR = (BOARD_PCLK1_HZ + baud / 2u) / baud;
    USART2_ICR = USART_ICR_ERRORS;
    cm_nvic_set_priority(STM32_IRQ_USART2, USART2_IRQ_PRIORITY);
    cm_nvic_enable(STM32_IRQ_USART2);
    /* 8 data bits, no parity (M = 0, PCE = 0); RXNEIE also reports overrun. */
    USART2_CR1 = USART_CR1_UE | USART_CR1_TE | USART_CR1_RE | USART_CR1_RXNEIE;
}

void USART2_IRQHandler(void)
{
    uint32_t isr = USART2_ISR;
    if ((isr & (USART_ISR_PE | USART_ISR_FE | USART_ISR_NF | USART_ISR_ORE)) != 0u) {
        USART2_ICR = USART_ICR_ERRORS; /* an uncleared ORE would re-enter forever */
        s_rx_errors = s_rx_errors + 1u;
    }
    if ((isr & USART_ISR_RXNE) != 0u) {
        uint8_t byte = (uint8_t)USART2_RDR; /* reading RDR clears RXNE */
        if (!byte_ring_push(&s_rx, byte)) {
            s_rx_overflows = s_rx_overflows + 1u;
        }
    }
    if ((USART2_CR1 & USART_CR1_TXEIE) != 0u && (isr & USART_ISR_TXE) != 0u) {
        uint8_t byte;
        if (byte_ring_pop(&s_tx, &byte)) {
            USART2_TDR = byte;
        } else {
            USART2_CR1 &= ~USART_CR1_TXEIE; /* drained: stop TXE interrupts until more data */
        }
    }
}

int usart2_read(uint8_t *buf, size_t cap)
{
    if (cap > (size_t)INT_MAX) {
        cap = (size_t)INT_MAX;
    }
    return (int)byte_ring_read(&s_rx, buf, cap);
}

int usart2_write(const uint8_t *buf, size_t len)
{
    if (len > (size_t)INT_MAX) {
        len = (size_t)INT_MAX;
    }
    size_t n = byte_ring_write(&s_tx, buf, len);
    if (n > 0u) {
        /* CR1 is also modified by the ISR: read-modify-write it with interrupts masked. */
        uint32_t primask = cm_irq_save();
        USART2_CR1 |= USART_CR1_TXEIE;
        cm_irq_restore(primask);
    }
    return (int)n;
}

struct usart2_stats usart2_get_stats(void)
{
    struct usart2_stats st = {s_rx_overflows, s_rx_errors};
    return st;
}
