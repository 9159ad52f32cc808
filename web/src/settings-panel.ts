// The settings dialog: one control per setting, bound to the store both ways. Settings the
// server cannot be told about yet are shown disabled (settings.ts SERVER_SUPPORTS).

import {
  DEFAULT_SETTINGS,
  FOV_RANGE,
  JPEG_QUALITY_CHOICES,
  MAX_FPS_CHOICES,
  RESOLUTION_SCALES,
  SENSITIVITY_RANGE,
  SERVER_SUPPORTS,
  type QualityMode,
  type Settings,
  type SettingsStore,
} from './settings';

export interface SettingsControls {
  sensitivity: HTMLInputElement;
  sensitivityValue: HTMLOutputElement;
  invertY: HTMLInputElement;
  maxFps: HTMLSelectElement;
  resolutionScale: HTMLSelectElement;
  name: HTMLInputElement;
  fov: HTMLInputElement;
  fovValue: HTMLOutputElement;
  quality: HTMLSelectElement;
  jpegQuality: HTMLSelectElement;
  defaults: HTMLButtonElement;
  close: HTMLButtonElement;
}

/** The JPEG quality choice that leaves it to the server. */
const SERVER_DEFAULT = '';

function fill(select: HTMLSelectElement, options: readonly [string, string][]): void {
  select.replaceChildren(...options.map(([value, label]) => new Option(label, value)));
}

export class SettingsPanel {
  constructor(
    private readonly dialog: HTMLDialogElement,
    private readonly controls: SettingsControls,
    private readonly store: SettingsStore,
    closed: () => void,
  ) {
    const { sensitivity, fov } = controls;
    Object.assign(sensitivity, { min: String(SENSITIVITY_RANGE.min), max: String(SENSITIVITY_RANGE.max), step: String(SENSITIVITY_RANGE.step) });
    Object.assign(fov, { min: String(FOV_RANGE.min), max: String(FOV_RANGE.max), step: String(FOV_RANGE.step) });
    fill(controls.maxFps, MAX_FPS_CHOICES.map((fps) => [String(fps), fps === 0 ? 'No limit' : `${fps} fps`]));
    fill(controls.resolutionScale, RESOLUTION_SCALES.map((scale) => [String(scale), `${Math.round(scale * 100)} %`]));
    fill(controls.quality, [
      ['fixed', 'Fixed'],
      ['auto', 'Auto: follows the link'],
    ]);
    fill(controls.jpegQuality, [[SERVER_DEFAULT, "The server's"], ...JPEG_QUALITY_CHOICES.map((q): [string, string] => [String(q), String(q)])]);
    fov.disabled = !SERVER_SUPPORTS.fov;
    controls.quality.disabled = !SERVER_SUPPORTS.quality;
    controls.jpegQuality.disabled = !SERVER_SUPPORTS.jpegQuality;

    const update = (change: Partial<Settings>): void => store.update(change);
    sensitivity.addEventListener('input', () => update({ sensitivity: Number(sensitivity.value) }));
    controls.invertY.addEventListener('change', () => update({ invertY: controls.invertY.checked }));
    controls.maxFps.addEventListener('change', () => update({ maxFps: Number(controls.maxFps.value) }));
    controls.resolutionScale.addEventListener('change', () => update({ resolutionScale: Number(controls.resolutionScale.value) }));
    fov.addEventListener('input', () => update({ fovDeg: Number(fov.value) }));
    controls.quality.addEventListener('change', () => update({ quality: controls.quality.value as QualityMode }));
    controls.jpegQuality.addEventListener('change', () =>
      update({ jpegQuality: controls.jpegQuality.value === SERVER_DEFAULT ? null : Number(controls.jpegQuality.value) }),
    );
    controls.name.addEventListener('change', () => update({ name: controls.name.value.trim() }));
    controls.defaults.addEventListener('click', () => update({ ...DEFAULT_SETTINGS }));
    controls.close.addEventListener('click', () => dialog.close());
    dialog.addEventListener('close', closed);
    store.onChange(() => this.show());
    this.show();
  }

  get open(): boolean {
    return this.dialog.open;
  }

  toggle(): void {
    if (this.dialog.open) this.dialog.close();
    else this.dialog.showModal();
  }

  /** The controls show the stored values. */
  private show(): void {
    const settings = this.store.value;
    const { controls } = this;
    controls.name.value = settings.name;
    controls.sensitivity.value = String(settings.sensitivity);
    controls.sensitivityValue.value = `${settings.sensitivity.toFixed(1)}×`;
    controls.invertY.checked = settings.invertY;
    controls.maxFps.value = String(settings.maxFps);
    controls.resolutionScale.value = String(settings.resolutionScale);
    controls.fov.value = String(settings.fovDeg ?? 90);
    controls.fovValue.value = settings.fovDeg === null ? "the scene's" : `${settings.fovDeg}°`;
    controls.quality.value = settings.quality;
    controls.jpegQuality.value = settings.jpegQuality === null ? SERVER_DEFAULT : String(settings.jpegQuality);
    // In auto the server picks the JPEG quality.
    controls.jpegQuality.disabled = !SERVER_SUPPORTS.jpegQuality || settings.quality === 'auto';
  }
}
