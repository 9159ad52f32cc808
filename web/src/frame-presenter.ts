// Draws decoded frames on the full-window canvas. The canvas' backing store is the stream's size
// in device pixels; a frame of another size (the server clamps, or a resize is in transit) is
// scaled to fit without distortion, centred on black.

import type { ViewSize } from './view-size';

/** Decodes a frame's JPEG off the main thread (never by swapping an <img> source). */
export function decodeJpeg(jpeg: Uint8Array<ArrayBuffer>): Promise<ImageBitmap> {
  return createImageBitmap(new Blob([jpeg], { type: 'image/jpeg' }));
}

export class CanvasPresenter {
  private readonly context: CanvasRenderingContext2D;
  private shown: ImageBitmap | null = null;

  constructor(private readonly canvas: HTMLCanvasElement) {
    const context = canvas.getContext('2d', { alpha: false });
    if (context === null) throw new Error('this browser cannot draw on a 2D canvas');
    this.context = context;
  }

  /** Sizes the backing store; resizing clears a canvas, so the last frame is drawn again. */
  resize(size: ViewSize): void {
    const width = Math.max(1, Math.round(size.width * size.dpr));
    const height = Math.max(1, Math.round(size.height * size.dpr));
    if (this.canvas.width === width && this.canvas.height === height) return;
    this.canvas.width = width;
    this.canvas.height = height;
    this.draw();
  }

  /** Shows a new frame; the canvas keeps it (to redraw after a resize) until the next one. */
  show(image: ImageBitmap): void {
    this.shown?.close();
    this.shown = image;
    this.draw();
  }

  private draw(): void {
    const { canvas, context } = this;
    context.fillStyle = '#000';
    context.fillRect(0, 0, canvas.width, canvas.height);
    const image = this.shown;
    if (image === null || image.width === 0 || image.height === 0) return;
    const scale = Math.min(canvas.width / image.width, canvas.height / image.height);
    const width = image.width * scale;
    const height = image.height * scale;
    context.drawImage(image, (canvas.width - width) / 2, (canvas.height - height) / 2, width, height);
  }
}
