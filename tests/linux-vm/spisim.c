// SPDX-License-Identifier: GPL-2.0
/*
 * spisim - a recording SPI controller for qlight's VM test.
 *
 * Registers SPI bus 0 with one device, chip select 0, whose modalias
 * ("dh2228fv") is in spidev's id table, so the kernel's real spidev driver
 * binds and /dev/spidev0.0 appears.  Every transfer is appended to
 * /sys/kernel/debug/spisim/log as a struct spisim_rec followed by its tx
 * bytes; writing anything to the log clears it.
 *
 * Each record carries the CLOCK_MONOTONIC time of the transfer, the number
 * of the spi_message it belongs to (so the checker can add up a message's
 * transfers), its speed, bits per word, the device's SPI mode, and the
 * levels of three GPIOs sampled at transfer time: DC, RESET and backlight
 * (global GPIO numbers given as module parameters; 0xff when unset).
 * fail_msg = n makes the transfers of the n-th message after a log clear
 * fail with -EIO (to test the port's error path); they are not logged.
 */
#include <linux/debugfs.h>
#include <linux/fs.h>
#include <linux/gpio.h>
#include <linux/gpio/consumer.h>
#include <linux/module.h>
#include <linux/mutex.h>
#include <linux/platform_device.h>
#include <linux/spi/spi.h>
#include <linux/timekeeping.h>
#include <linux/vmalloc.h>

#define SPISIM_LOG_BYTES (64u << 20)

static int dc_gpio = -1, reset_gpio = -1, bl_gpio = -1, fail_msg;
module_param(dc_gpio, int, 0644);
MODULE_PARM_DESC(dc_gpio, "global GPIO number of the panel's DC line");
module_param(reset_gpio, int, 0644);
MODULE_PARM_DESC(reset_gpio, "global GPIO number of the panel's RESET line");
module_param(bl_gpio, int, 0644);
MODULE_PARM_DESC(bl_gpio, "global GPIO number of the backlight line");
module_param(fail_msg, int, 0644);
MODULE_PARM_DESC(fail_msg, "fail the transfers of the n-th message after the log is cleared with -EIO (0: never)");

struct spisim_rec {
	u64 t_ns;
	u32 len;
	u32 speed_hz;
	u32 msg;
	u8 bpw;
	u8 mode;
	u8 dc, rst, bl;
	u8 flags;	/* 1 tx, 2 rx, 4 cs_change */
	u16 pad;
} __packed;

static char *logbuf;
static size_t loglen;
static u32 msg_seq;
static bool overflow;
static DEFINE_MUTEX(loglock);
static struct platform_device *pdev;
static struct spi_controller *ctlr;
static struct dentry *dir;

static u8 sample(int gpio)
{
	struct gpio_desc *d;

	if (gpio < 0)
		return 0xff;
	d = gpio_to_desc(gpio);
	if (!d)
		return 0xfe;
	/* gpio-sim may sleep: this runs in the message pump's thread. */
	return gpiod_get_raw_value_cansleep(d) ? 1 : 0;
}

static int spisim_prepare_message(struct spi_controller *c, struct spi_message *m)
{
	mutex_lock(&loglock);
	msg_seq++;
	mutex_unlock(&loglock);
	return 0;
}

static int spisim_transfer_one(struct spi_controller *c, struct spi_device *spi,
			       struct spi_transfer *t)
{
	struct spisim_rec r = {
		.t_ns = ktime_get_ns(),
		.len = t->len,
		.speed_hz = t->speed_hz,
		.bpw = t->bits_per_word,
		.mode = spi->mode & 0xff,
		.dc = sample(READ_ONCE(dc_gpio)),
		.rst = sample(READ_ONCE(reset_gpio)),
		.bl = sample(READ_ONCE(bl_gpio)),
		.flags = (t->tx_buf ? 1 : 0) | (t->rx_buf ? 2 : 0) | (t->cs_change ? 4 : 0),
	};

	mutex_lock(&loglock);
	r.msg = msg_seq;
	if (READ_ONCE(fail_msg) > 0 && msg_seq == (u32)READ_ONCE(fail_msg)) {
		mutex_unlock(&loglock);
		return -EIO;
	}
	if (loglen + sizeof(r) + t->len <= SPISIM_LOG_BYTES) {
		memcpy(logbuf + loglen, &r, sizeof(r));
		loglen += sizeof(r);
		if (t->tx_buf)
			memcpy(logbuf + loglen, t->tx_buf, t->len);
		else
			memset(logbuf + loglen, 0, t->len);
		loglen += t->len;
	} else {
		overflow = true;
	}
	mutex_unlock(&loglock);
	if (t->rx_buf)
		memset(t->rx_buf, 0, t->len);
	return 0;	/* done, synchronously */
}

static ssize_t log_read(struct file *f, char __user *u, size_t n, loff_t *pos)
{
	ssize_t r;

	mutex_lock(&loglock);
	r = simple_read_from_buffer(u, n, pos, logbuf, loglen);
	mutex_unlock(&loglock);
	return r;
}

static ssize_t log_write(struct file *f, const char __user *u, size_t n, loff_t *pos)
{
	mutex_lock(&loglock);
	loglen = 0;
	msg_seq = 0;
	overflow = false;
	mutex_unlock(&loglock);
	return n;
}

static const struct file_operations log_fops = {
	.owner = THIS_MODULE,
	.read = log_read,
	.write = log_write,
	.llseek = default_llseek,
};

static int overflow_get(void *data, u64 *val)
{
	*val = overflow;
	return 0;
}
DEFINE_DEBUGFS_ATTRIBUTE(overflow_fops, overflow_get, NULL, "%llu\n");

static int __init spisim_init(void)
{
	struct spi_board_info bi = {
		.modalias = "dh2228fv",
		.max_speed_hz = 100000000,
		.chip_select = 0,
		.mode = SPI_MODE_0,
	};
	int ret;

	logbuf = vmalloc(SPISIM_LOG_BYTES);
	if (!logbuf)
		return -ENOMEM;
	pdev = platform_device_register_simple("spisim", -1, NULL, 0);
	if (IS_ERR(pdev)) {
		ret = PTR_ERR(pdev);
		goto err_buf;
	}
	ctlr = spi_alloc_master(&pdev->dev, 0);
	if (!ctlr) {
		ret = -ENOMEM;
		goto err_pdev;
	}
	ctlr->bus_num = 0;
	ctlr->num_chipselect = 1;
	ctlr->mode_bits = SPI_CPOL | SPI_CPHA | SPI_CS_HIGH | SPI_LSB_FIRST | SPI_3WIRE | SPI_NO_CS;
	ctlr->bits_per_word_mask = SPI_BPW_MASK(8) | SPI_BPW_MASK(16);
	ctlr->min_speed_hz = 100000;
	ctlr->max_speed_hz = 100000000;
	ctlr->prepare_message = spisim_prepare_message;
	ctlr->transfer_one = spisim_transfer_one;
	ret = spi_register_controller(ctlr);
	if (ret) {
		spi_controller_put(ctlr);
		goto err_pdev;
	}
	if (!spi_new_device(ctlr, &bi)) {
		ret = -ENODEV;
		goto err_ctlr;
	}
	dir = debugfs_create_dir("spisim", NULL);
	debugfs_create_file("log", 0600, dir, NULL, &log_fops);
	debugfs_create_file_unsafe("overflow", 0400, dir, NULL, &overflow_fops);
	return 0;

err_ctlr:
	spi_unregister_controller(ctlr);
err_pdev:
	platform_device_unregister(pdev);
err_buf:
	vfree(logbuf);
	return ret;
}

static void __exit spisim_exit(void)
{
	debugfs_remove_recursive(dir);
	spi_unregister_controller(ctlr);
	platform_device_unregister(pdev);
	vfree(logbuf);
}

module_init(spisim_init);
module_exit(spisim_exit);
MODULE_LICENSE("GPL");
MODULE_DESCRIPTION("recording SPI controller for qlight's VM test");
