/*
 * examples/firmware/readme_band.c - the README's "Using qlight in firmware"
 * code: render band by band and push each band through the panel bus seam.
 * spi_write, gpio_dc and delay_ms stand for the board's own functions;
 * `make test` compiles this file for Cortex-M0+ so the README stays true.
 */
#include <stddef.h>
#include <stdint.h>
#include <qlight/qlight.h>

void spi_write(const uint8_t *b, size_t n);   /* the board's SPI transmit */
void gpio_dc(int level);                      /* the board's DC pin */
void delay_ms(uint32_t ms);
void show(const ql_mesh *mesh, const ql_mat4 *model, const ql_mat4 *view, const ql_mat4 *proj,
          const ql_scene *scene, const ql_material *mat);

#define W 240
#define H 240
#define ROWS 8                                  /* 16 KB parts: 2 x 3.75 KB of band */
static uint32_t band_px[ROWS * W * 2 / 4];      /* RGB565 big-endian, 4-byte aligned */
static uint16_t band_z[ROWS * W];
static ql_draw_ctx draw;
static ql_panel panel;

static int bus_cmd(void *u, const uint8_t *b, size_t n)  { (void)u; gpio_dc(0); spi_write(b, n); return 0; }
static int bus_data(void *u, const uint8_t *b, size_t n) { (void)u; gpio_dc(1); spi_write(b, n); return 0; }
static void bus_wait(void *u, uint32_t ms)               { (void)u; delay_ms(ms); }

static void render(void *u, const ql_band *b) { (void)u; ql_draw_band(&draw, b); }
static void flush(void *u, int32_t x0, int32_t y0, int32_t x1, int32_t y1, const void *px)
{ (void)u; ql_panel_flush(&panel, x0, y0, x1, y1, px); }

void show(const ql_mesh *mesh, const ql_mat4 *model, const ql_mat4 *view, const ql_mat4 *proj,
          const ql_scene *scene, const ql_material *mat)
{
    ql_panel_bus bus = {0};
    ql_panel_config pc = {0};
    ql_draw_params dp = {0};
    ql_frame_config fc = {0};
    ql_frame fr;

    bus.write_cmd = bus_cmd; bus.write_data = bus_data; bus.delay_ms = bus_wait;
    pc.model = QL_PANEL_ST7789_240X240;
    ql_panel_init(&panel, &bus, &pc);

    dp.mesh = mesh; dp.model = model; dp.view = view; dp.proj = proj;
    dp.scene = scene; dp.material = mat; dp.shading = QL_SHADE_GOURAUD;
    /* No vertex buffer: the vertex work is redone per band (small RAM).  Pass
     * ql_draw_vertex[vertex_count] + ql_draw_tri[triangle_count] to do it once a frame. */
    ql_draw_begin(&draw, &dp, W, H, NULL, 0, NULL, 0);

    fc.format = QL_FMT_RGB565_BE; fc.width = W; fc.height = H; fc.band_rows = ROWS;
    fc.pixels[0] = band_px; fc.depth = band_z; fc.render = render; fc.flush = flush;
    ql_frame_init(&fr, &fc);
    ql_frame_render(&fr);                       /* every band: clear, draw, flush */
    ql_panel_backlight(&panel, 1);
}
