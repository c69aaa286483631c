// The page's CSS, injected by main.js so that the bundle carries the whole viewer.
export const STYLE = `
html, body { margin: 0; height: 100%; font: 13px/1.35 "DejaVu Sans", Arial, sans-serif; color: #222; background: #f5f5f5; }
#app { display: grid; grid-template-columns: 1fr 290px; grid-template-rows: 1fr auto; height: 100vh; }
#view { position: relative; grid-column: 1; grid-row: 1; overflow: hidden; min-height: 200px; }
#view canvas { display: block; }
#header { position: absolute; left: 12px; top: 10px; background: rgba(255,255,255,0.85); padding: 6px 10px; border-radius: 4px; }
#header .title { font-weight: bold; font-size: 15px; }
#header .mode { color: #0b4f8a; }
#views { position: absolute; right: 10px; top: 10px; }
#views button { margin-left: 4px; }
#views #follow { margin-left: 12px; }
#views #follow.on { background: #0b4f8a; color: #fff; border: 1px solid #0b4f8a; }
#side { grid-column: 2; grid-row: 1 / span 2; overflow-y: auto; background: #fff; border-left: 1px solid #ccc; padding: 0 10px; }
#side h2 { font-size: 14px; margin: 12px 0 6px; }
#events { list-style: none; margin: 0; padding: 0; }
#events li { padding: 4px 6px; margin-bottom: 3px; border-left: 4px solid #888; background: #f3f3f3; cursor: pointer; color: #888; }
#events li.past { color: #111; background: #e9f0f8; }
#events li .time { display: inline-block; width: 58px; font-variant-numeric: tabular-nums; }
#events li .kind { font-weight: bold; margin-right: 6px; }
#events li.grasp { border-color: #009e73; } #events li.release { border-color: #e69f00; }
#events li.fall, #events li.diverged { border-color: #c0392b; } #events li.mode_change { border-color: #0072b2; }
#legend { list-style: none; margin: 0; padding: 0; }
#legend .swatch { display: inline-block; width: 12px; height: 12px; margin-right: 6px; border-radius: 6px; vertical-align: -1px; }
#bar { grid-column: 1; grid-row: 2; display: flex; flex-wrap: wrap; align-items: center; gap: 8px; padding: 8px 12px; background: #fff; border-top: 1px solid #ccc; }
#slider { flex: 1 1 300px; }
#clock { width: 120px; font-variant-numeric: tabular-nums; }
#timeline { position: relative; flex: 1 1 100%; height: 22px; background: #eee; border: 1px solid #bbb; cursor: pointer; }
#timeline .segment { position: absolute; top: 0; height: 100%; opacity: 0.55; overflow: hidden; white-space: nowrap; }
#timeline .segment span { padding-left: 4px; font-size: 11px; color: #000; line-height: 22px; }
#timeline .tick { position: absolute; top: -3px; width: 2px; height: 28px; background: #333; }
#timeline .tick.fall, #timeline .tick.diverged { background: #c0392b; }
#cursor { position: absolute; top: -4px; width: 3px; height: 30px; margin-left: -1px; background: #000; }
#error { color: #b00; padding: 20px; white-space: pre-wrap; }
`;
